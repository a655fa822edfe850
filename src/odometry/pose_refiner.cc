#include "odometry/pose_refiner.h"

#include <cmath>
#include <limits>

#include <ceres/ceres.h>

namespace sigma {
namespace {

// Row-major R = Rz(yaw) Ry(pitch) Rx(roll) of v = [roll, pitch, yaw, ...] (common/pose.h).
template <typename T>
void zyxMatrix(const T* v, T* R) {
  using std::cos;
  using std::sin;
  const T cr = cos(v[0]), sr = sin(v[0]), cp = cos(v[1]), sp = sin(v[1]), cy = cos(v[2]),
          sy = sin(v[2]);
  const T M[9] = {cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr,
                  sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr,
                  -sp,     cp * sr,                cp * cr};
  for (int k = 0; k < 9; ++k) R[k] = M[k];
}

// out = R p.
template <typename T>
void rotateZyx(const T* v, const T* p, T* out) {
  T R[9];
  zyxMatrix(v, R);
  for (int r = 0; r < 3; ++r) out[r] = R[3 * r] * p[0] + R[3 * r + 1] * p[1] + R[3 * r + 2] * p[2];
}

// out = R^T p.
template <typename T>
void rotateZyxTransposed(const T* v, const T* p, T* out) {
  T R[9];
  zyxMatrix(v, R);
  for (int c = 0; c < 3; ++c) out[c] = R[c] * p[0] + R[3 + c] * p[1] + R[6 + c] * p[2];
}

// Reprojection of a 3D point into the other stereo pair of the two frames.
//   forward:  P (previous frame) -> current camera: P_cur = R^T (P - t)
//   backward: P (current frame)  -> previous camera: P_prev = R P + t
struct ReprojectionCost {
  ReprojectionCost(const StereoCamera& cam, const Eigen::Vector3d& P, const Eigen::Vector3d& uvd,
                   bool forward, bool use_right, double sigma)
      : cam(cam), P(P), uvd(uvd), forward(forward), use_right(use_right), inv_sigma(1.0 / sigma) {}

  template <typename T>
  bool operator()(const T* v, T* res) const {
    T q[3];
    const T p[3] = {T(P.x()), T(P.y()), T(P.z())};
    if (forward) {
      const T d[3] = {p[0] - v[3], p[1] - v[4], p[2] - v[5]};
      rotateZyxTransposed(v, d, q);
    } else {
      rotateZyx(v, p, q);
      q[0] += v[3];
      q[1] += v[4];
      q[2] += v[5];
    }
    if (q[2] < T(1e-3)) {  // behind the camera: drop for this evaluation
      res[0] = res[1] = res[2] = T(0);
      return true;
    }
    const T iz = T(1) / q[2];
    const T u = T(cam.fx) * q[0] * iz + T(cam.cx);
    const T w = T(cam.fy) * q[1] * iz + T(cam.cy);
    const T disp = T(cam.fx * cam.baseline) * iz;
    res[0] = (u - T(uvd.x())) * T(inv_sigma);
    res[1] = (w - T(uvd.y())) * T(inv_sigma);
    res[2] = use_right ? ((u - disp) - T(uvd.x() - uvd.z())) * T(inv_sigma) : T(0);
    return true;
  }

  const StereoCamera cam;
  const Eigen::Vector3d P, uvd;
  const bool forward, use_right;
  const double inv_sigma;
};

double maxAbsError(const ReprojectionCost& c, const double* v) {
  double r[3];
  c(v, r);
  // Behind the camera also yields zeros; detect it explicitly.
  double q[3];
  const double p[3] = {c.P.x(), c.P.y(), c.P.z()};
  if (c.forward) {
    const double d[3] = {p[0] - v[3], p[1] - v[4], p[2] - v[5]};
    rotateZyxTransposed(v, d, q);
  } else {
    rotateZyx(v, p, q);
    q[2] += v[5];
  }
  if (q[2] < 1e-3) return std::numeric_limits<double>::infinity();
  const double s = 1.0 / c.inv_sigma;
  return s * std::max(std::abs(r[0]), std::max(std::abs(r[1]), std::abs(r[2])));
}

// A reprojection residual carries the pixel noise of both frames: the observation, and the
// triangulated point, which reprojects with (nearly) the noise of its own pixels.
double residualSigma(const PoseRefinerParams& p) { return std::sqrt(2.0) * p.pixel_sigma; }

std::vector<ReprojectionCost> makeCosts(const StereoCamera& cam,
                                        const std::vector<StereoCorrespondence>& corr,
                                        const PoseRefinerParams& p) {
  std::vector<ReprojectionCost> costs;
  const double s = residualSigma(p);
  for (const auto& c : corr) {
    costs.emplace_back(cam, c.P_prev, c.uvd_cur, true, p.use_right_image, s);
    if (p.symmetric) costs.emplace_back(cam, c.P_cur, c.uvd_prev, false, p.use_right_image, s);
  }
  return costs;
}

}  // namespace

std::vector<double> reprojectionErrors(const StereoCamera& cam,
                                       const std::vector<StereoCorrespondence>& corr,
                                       const Eigen::Isometry3d& T_prev_cur,
                                       const PoseRefinerParams& p) {
  const Vector6d v = rpyXyzFromPose(T_prev_cur);
  const auto costs = makeCosts(cam, corr, p);
  const int per = p.symmetric ? 2 : 1;
  std::vector<double> err(corr.size(), 0.0);
  for (size_t i = 0; i < corr.size(); ++i)
    for (int k = 0; k < per; ++k) err[i] = std::max(err[i], maxAbsError(costs[per * i + k], v.data()));
  return err;
}

PoseRefinement refinePose(const StereoCamera& cam, const std::vector<StereoCorrespondence>& corr,
                          const Eigen::Isometry3d& initial, const PoseRefinerParams& p) {
  PoseRefinement out;
  out.delta = initial;
  if (corr.size() < 3) return out;
  Vector6d v = rpyXyzFromPose(initial);
  ceres::Problem::Options popt;
  popt.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(popt);
  ceres::HuberLoss huber(p.huber_sigmas > 0 ? p.huber_sigmas : 1.0);
  ceres::LossFunction* loss = p.huber_sigmas > 0 ? &huber : nullptr;
  const auto costs = makeCosts(cam, corr, p);
  for (const auto& c : costs)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ReprojectionCost, 3, 6>(new ReprojectionCost(c)), loss,
        v.data());
  ceres::Solver::Options opt;
  opt.linear_solver_type = ceres::DENSE_QR;
  opt.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  opt.max_num_iterations = p.max_iterations;
  opt.num_threads = 1;
  opt.logging_type = ceres::SILENT;
  opt.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary summary;
  ceres::Solve(opt, &problem, &summary);
  out.converged = summary.IsSolutionUsable() && std::isfinite(summary.final_cost);
  out.cost = summary.final_cost;
  out.iterations = static_cast<int>(summary.iterations.size());
  out.delta = poseFromRpyXyz(v);

  // Unweighted residual statistics.
  double sq = 0;
  int m = 0;
  const int per = p.symmetric ? 2 : 1;
  out.errors_px.assign(corr.size(), 0.0);
  for (size_t i = 0; i < costs.size(); ++i) {
    double r[3];
    costs[i](v.data(), r);
    const int comps = p.use_right_image ? 3 : 2;
    for (int k = 0; k < comps; ++k) sq += r[k] * r[k] * residualSigma(p) * residualSigma(p);
    m += comps;
    out.errors_px[i / per] = std::max(out.errors_px[i / per], maxAbsError(costs[i], v.data()));
  }
  out.rms_px = m > 0 ? std::sqrt(sq / m) : 0;

  if (out.converged) {
    ceres::Covariance::Options copt;
    copt.algorithm_type = ceres::DENSE_SVD;
    copt.num_threads = 1;
    ceres::Covariance covariance(copt);
    std::vector<std::pair<const double*, const double*>> blocks{{v.data(), v.data()}};
    if (covariance.Compute(blocks, &problem)) {
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> c;
      covariance.GetCovarianceBlock(v.data(), v.data(), c.data());
      out.covariance = c;
      // The forward and backward residuals of a correspondence use the same four pixel
      // measurements (almost fully correlated): count that information once.
      if (p.symmetric) out.covariance *= 2.0;
      if (p.scale_covariance && m > 6) {
        const double chi2 = 2.0 * summary.final_cost / (m - 6);
        if (chi2 > 1.0) out.covariance *= chi2;
      }
      out.covariance_ok = out.covariance.allFinite();
    }
  }
  return out;
}

}  // namespace sigma
