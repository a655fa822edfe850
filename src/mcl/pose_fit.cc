#include "mcl/pose_fit.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "common/rigid_transform.h"

namespace sigma {
namespace mcl {

Eigen::Matrix3d expSO3(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Cost and (optionally) normal equations at pose (R, t).
double evaluate(const std::vector<const Correspondence*>& pts, const Eigen::Matrix3d& R,
                const Eigen::Vector3d& t, const PoseFitParams& p, Matrix6d* H, Vector6d* g) {
  double cost = 0;
  if (H) H->setZero();
  if (g) g->setZero();
  for (const Correspondence* c : pts) {
    const Eigen::Vector3d RP = R * c->P_obs;
    const Eigen::Vector3d e = RP + t - c->P_map;
    Eigen::Matrix3d C = c->C_map;
    if (p.include_view_covariance) C += R * c->C_obs * R.transpose();
    C.diagonal().array() += p.min_variance;
    const Eigen::Matrix3d W = C.inverse();
    cost += e.dot(W * e);
    if (H) {
      Eigen::Matrix<double, 3, 6> J;  // d e / d [dT, w]
      J.leftCols<3>().setIdentity();
      J.rightCols<3>() = -skew(RP);
      const Eigen::Matrix<double, 6, 3> JtW = J.transpose() * W;
      *H += JtW * J;
      *g += JtW * e;
    }
  }
  return cost;
}

}  // namespace

PoseFit fitPose(const std::vector<Correspondence>& corr, const std::vector<int>* idx,
                const PoseFitParams& p, const Eigen::Isometry3d& start) {
  PoseFit fit;
  std::vector<const Correspondence*> pts;
  if (idx) {
    for (int i : *idx) pts.push_back(&corr[i]);
  } else {
    for (const auto& c : corr) pts.push_back(&c);
  }
  if (pts.size() < 3) return fit;
  Eigen::Matrix3d R = start.linear();
  Eigen::Vector3d t = start.translation();
  if (p.start_from_rigid_fit) {
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<double> w;
    for (const Correspondence* c : pts) {
      src.push_back(c->P_obs);
      dst.push_back(c->P_map);
      w.push_back(1.0 / (c->C_map.trace() + c->C_obs.trace() + 1e-9));
    }
    Eigen::Isometry3d T0;
    if (!fitRigidTransform(src, dst, &w, &T0)) return fit;
    R = T0.linear();
    t = T0.translation();
  }
  Matrix6d H;
  Vector6d g;
  double cost = evaluate(pts, R, t, p, &H, &g);
  double lambda = p.initial_lambda;
  int it = 0;
  for (; it < p.max_iterations; ++it) {
    Matrix6d A = H;
    A.diagonal() += lambda * (H.diagonal().array() + 1e-9).matrix();
    const Vector6d step = -A.ldlt().solve(g);
    if (!step.allFinite()) return fit;
    const Eigen::Matrix3d R2 = expSO3(step.tail<3>()) * R;
    const Eigen::Vector3d t2 = t + step.head<3>();
    Matrix6d H2;
    Vector6d g2;
    const double cost2 = evaluate(pts, R2, t2, p, &H2, &g2);
    if (cost2 < cost) {
      R = R2;
      t = t2;
      cost = cost2;
      H = H2;
      g = g2;
      lambda = std::max(lambda * 0.2, 1e-9);
      if (step.norm() < p.step_tolerance) break;
    } else {
      lambda *= 10;
      if (lambda > 1e8) break;
    }
  }
  // Re-orthonormalise and report.
  Eigen::Quaterniond q(R);
  q.normalize();
  fit.pose.linear() = q.toRotationMatrix();
  fit.pose.translation() = t;
  fit.cost = cost;
  fit.iterations = it;
  Eigen::LDLT<Matrix6d> ldlt(H);
  fit.covariance = ldlt.solve(Matrix6d::Identity());
  fit.ok = std::isfinite(cost) && fit.pose.matrix().allFinite() && fit.covariance.allFinite() &&
           ldlt.info() == Eigen::Success;
  return fit;
}

}  // namespace mcl
}  // namespace sigma
