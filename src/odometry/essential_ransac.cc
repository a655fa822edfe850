#include "odometry/essential_ransac.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SVD>

namespace sigma {
namespace {

// Hartley normalisation: centroid to the origin, mean distance sqrt(2).
Eigen::Matrix3d normaliser(const std::vector<Eigen::Vector2d>& pts, const std::vector<int>& idx) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (int i : idx) c += pts[i];
  c /= static_cast<double>(idx.size());
  double mean = 0;
  for (int i : idx) mean += (pts[i] - c).norm();
  mean /= static_cast<double>(idx.size());
  const double s = mean > 1e-12 ? std::sqrt(2.0) / mean : 1.0;
  Eigen::Matrix3d T;
  T << s, 0, -s * c.x(), 0, s, -s * c.y(), 0, 0, 1;
  return T;
}

}  // namespace

Eigen::Matrix3d essentialEightPoint(const std::vector<Eigen::Vector2d>& prev,
                                    const std::vector<Eigen::Vector2d>& cur,
                                    const std::vector<int>& indices) {
  const Eigen::Matrix3d Tp = normaliser(prev, indices), Tc = normaliser(cur, indices);
  Eigen::MatrixXd A(std::max<size_t>(indices.size(), 9), 9);
  A.setZero();
  for (size_t k = 0; k < indices.size(); ++k) {
    const Eigen::Vector3d p = Tp * prev[indices[k]].homogeneous();
    const Eigen::Vector3d c = Tc * cur[indices[k]].homogeneous();
    A.row(k) << c.x() * p.x(), c.x() * p.y(), c.x(), c.y() * p.x(), c.y() * p.y(), c.y(), p.x(),
        p.y(), 1.0;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const Eigen::VectorXd e = svd.matrixV().col(8);
  Eigen::Matrix3d En;
  En << e(0), e(1), e(2), e(3), e(4), e(5), e(6), e(7), e(8);
  Eigen::Matrix3d E = Tc.transpose() * En * Tp;
  Eigen::JacobiSVD<Eigen::Matrix3d> s(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  E = s.matrixU() * Eigen::Vector3d(1, 1, 0).asDiagonal() * s.matrixV().transpose();
  return E;
}

double sampsonDistance(const Eigen::Matrix3d& E, const Eigen::Vector2d& prev,
                       const Eigen::Vector2d& cur) {
  const Eigen::Vector3d p = prev.homogeneous(), c = cur.homogeneous();
  const Eigen::Vector3d Ep = E * p, Etc = E.transpose() * c;
  const double num = c.dot(Ep);
  const double den = Ep.x() * Ep.x() + Ep.y() * Ep.y() + Etc.x() * Etc.x() + Etc.y() * Etc.y();
  if (den <= 1e-30) return 1e30;
  return std::abs(num) / std::sqrt(den);
}

int decomposeEssential(const Eigen::Matrix3d& E, const std::vector<Eigen::Vector2d>& prev,
                       const std::vector<Eigen::Vector2d>& cur, const std::vector<bool>& inliers,
                       Eigen::Matrix3d* R_out, Eigen::Vector3d* t_out) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(E, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d U = svd.matrixU(), V = svd.matrixV();
  if (U.determinant() < 0) U.col(2) *= -1;
  if (V.determinant() < 0) V.col(2) *= -1;
  Eigen::Matrix3d W;
  W << 0, -1, 0, 1, 0, 0, 0, 0, 1;
  const Eigen::Matrix3d Rs[2] = {U * W * V.transpose(), U * W.transpose() * V.transpose()};
  const Eigen::Vector3d ts[2] = {U.col(2), -U.col(2)};
  int best = -1;
  for (const auto& R : Rs) {
    for (const auto& t : ts) {
      // x_cur * lc = R x_prev * lp + t  ->  [R xp, -xc] [lp; lc] = -t
      int front = 0;
      for (size_t i = 0; i < prev.size(); ++i) {
        if (!inliers[i]) continue;
        Eigen::Matrix<double, 3, 2> A;
        A.col(0) = R * prev[i].homogeneous();
        A.col(1) = -cur[i].homogeneous();
        const Eigen::Vector2d l = (A.transpose() * A).ldlt().solve(-A.transpose() * t);
        if (l(0) > 0 && l(1) > 0) ++front;
      }
      // Ties (e.g. no parallax) go to the rotation closest to the identity.
      const bool better = front > best ||
                          (front == best && R.trace() > R_out->trace());
      if (better) {
        best = front;
        *R_out = R;
        *t_out = t;
      }
    }
  }
  return best;
}

EssentialResult estimateEssentialRansac(const std::vector<Eigen::Vector2d>& prev,
                                        const std::vector<Eigen::Vector2d>& cur,
                                        const EssentialRansacParams& p) {
  EssentialResult res;
  const int n = static_cast<int>(prev.size());
  res.inliers.assign(n, false);
  if (n < 8 || cur.size() != prev.size()) return res;
  const double thr = p.threshold_px / std::max(1e-12, p.focal_px);
  std::mt19937 rng(p.seed);
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;

  auto countInliers = [&](const Eigen::Matrix3d& E, std::vector<bool>* mask) {
    int count = 0;
    for (int i = 0; i < n; ++i) {
      const bool in = sampsonDistance(E, prev[i], cur[i]) <= thr;
      (*mask)[i] = in;
      count += in;
    }
    return count;
  };

  std::vector<bool> mask(n);
  int best = 0;
  int needed = p.max_iterations;
  int it = 0;
  for (; it < needed && it < p.max_iterations; ++it) {
    // 8 distinct indices (partial Fisher-Yates on a copy keeps it seed-deterministic).
    std::vector<int> sample(8);
    for (int k = 0; k < 8; ++k) {
      std::uniform_int_distribution<int> pick(k, n - 1);
      std::swap(all[k], all[pick(rng)]);
      sample[k] = all[k];
    }
    const Eigen::Matrix3d E = essentialEightPoint(prev, cur, sample);
    const int c = countInliers(E, &mask);
    if (c > best) {
      best = c;
      res.E = E;
      res.inliers = mask;
      const double w = static_cast<double>(c) / n;
      const double denom = std::log(std::max(1e-12, 1.0 - std::pow(w, 8)));
      if (denom < 0)
        needed = std::min(p.max_iterations,
                          static_cast<int>(std::ceil(std::log(1.0 - p.confidence) / denom)));
    }
  }
  res.iterations = it;
  if (best < 8) return res;
  // Refit on all inliers (twice: the inlier set can grow).
  for (int round = 0; round < 2; ++round) {
    std::vector<int> idx;
    for (int i = 0; i < n; ++i)
      if (res.inliers[i]) idx.push_back(i);
    const Eigen::Matrix3d E = essentialEightPoint(prev, cur, idx);
    const int c = countInliers(E, &mask);
    if (c < best) break;
    best = c;
    res.E = E;
    res.inliers = mask;
  }
  res.num_inliers = best;
  decomposeEssential(res.E, prev, cur, res.inliers, &res.R, &res.t);
  res.ok = true;
  return res;
}

}  // namespace sigma
