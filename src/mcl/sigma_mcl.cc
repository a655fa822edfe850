#include "mcl/sigma_mcl.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "common/timing.h"
#include "common/parallel_for.h"
#include "mcl/resampling.h"

namespace sigma {
namespace mcl {

SigmaMcl::SigmaMcl(std::shared_ptr<const LandmarkMap> map, const MclParams& params)
    : map_(std::move(map)),
      params_(params),
      obs_(params.observation),
      motion_(params.motion),
      rng_(params.seed) {
  if (!map_) throw std::invalid_argument("sigma_mcl: no landmark map");
  if (params_.particles < 1) throw std::invalid_argument("sigma_mcl: particles must be >= 1");
  if (!(params_.mixing_ratio >= 0 && params_.mixing_ratio <= 1))
    throw std::invalid_argument("sigma_mcl: mixing_ratio must be in [0, 1]");
  if (params_.min_particles < 0 || params_.max_particles < 0 ||
      minParticles() > maxParticles())
    throw std::invalid_argument("sigma_mcl: need 0 <= min_particles <= max_particles (" +
                                std::to_string(params_.min_particles) + ", " +
                                std::to_string(params_.max_particles) + ")");
}

void SigmaMcl::setParams(const MclParams& params) {
  const MclParams old = params_;
  params_ = params;
  if (params_.particles < 1 || !(params_.mixing_ratio >= 0 && params_.mixing_ratio <= 1) ||
      params_.min_particles < 0 || params_.max_particles < 0 || minParticles() > maxParticles()) {
    params_ = old;
    throw std::invalid_argument("sigma_mcl: invalid parameters (particles >= 1, mixing_ratio in "
                                "[0, 1], 0 <= min_particles <= max_particles)");
  }
  obs_ = ObservationModel(params_.observation);
  motion_ = MotionModel(params_.motion);
}

std::vector<int> SigmaMcl::kldResample(const std::vector<Eigen::Isometry3d>& next,
                                       const std::vector<double>& w) {
  const int lo = minParticles(), hi = maxParticles();
  std::vector<int> idx = lowVarianceResample(w, hi, rng_);
  if (lo == hi) return idx;
  std::shuffle(idx.begin(), idx.end(), rng_);
  // Bins (x, y, z, heading) of the samples drawn so far; required count for k bins (Fox 2003):
  //   n = (k - 1) / (2 err) * (1 - 2 / (9 (k - 1)) + sqrt(2 / (9 (k - 1))) z)^3.
  std::vector<std::array<long, 4>> bins;
  auto binOf = [&](const Eigen::Isometry3d& T) {
    const Eigen::Vector3d z = T.linear().col(2);  // optical axis in the map
    return std::array<long, 4>{std::lround(std::floor(T.translation().x() / params_.kld_bin_xyz)),
                               std::lround(std::floor(T.translation().y() / params_.kld_bin_xyz)),
                               std::lround(std::floor(T.translation().z() / params_.kld_bin_xyz)),
                               std::lround(std::floor(std::atan2(z.y(), z.x()) / params_.kld_bin_yaw))};
  };
  int n = 0;
  for (; n < hi; ++n) {
    const auto b = binOf(next[idx[n]]);
    if (std::find(bins.begin(), bins.end(), b) == bins.end()) bins.push_back(b);
    const double k = static_cast<double>(bins.size());
    double need = lo;
    if (k > 1) {
      const double a = 2.0 / (9.0 * (k - 1));
      need = std::max<double>(lo, (k - 1) / (2 * params_.kld_err) *
                                      std::pow(1 - a + std::sqrt(a) * params_.kld_z, 3));
    }
    if (n + 1 >= need) {
      ++n;
      break;
    }
  }
  idx.resize(std::min(std::max(n, lo), hi));
  return idx;
}

void SigmaMcl::initializeAround(const Eigen::Isometry3d& pose, const Matrix6d& covariance) {
  particles_.clear();
  for (int i = 0; i < maxParticles(); ++i) particles_.push_back(perturbPose(pose, covariance, rng_));
  weights_.assign(particles_.size(), 1.0 / particles_.size());
  initialized_ = true;
  lost_count_ = 0;
  grace_left_ = params_.initial_pose_grace;
  estimate();
}

void SigmaMcl::seedFromDual(const DualProposal& dual) {
  particles_.clear();
  for (int i = 0; i < maxParticles(); ++i) particles_.push_back(dual.sample(rng_));
  // Drawn from q~ = p(y|s)/pi(y): already distributed as the observation says; equal weights.
  weights_.assign(particles_.size(), 1.0 / particles_.size());
  initialized_ = true;
  lost_count_ = 0;
  estimate();
}

void SigmaMcl::predict(const MotionInput& u) {
  if (!initialized_) return;
  Eigen::LLT<Matrix6d> llt(motion_.noiseCovariance(u));
  const Matrix6d L = llt.matrixL();
  for (auto& p : particles_) p = MotionModel::sample(p, u, L, rng_);
  estimate();
}

MclUpdateReport SigmaMcl::update(const StereoFrame& frame, const MotionInput& u) {
  MclUpdateReport rep;
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  const auto corr = findCorrespondences(*map_, frame, params_.correspondences);
  rep.correspondences = static_cast<int>(corr.size());
  rep.ms_correspondences = msSince(t0);
  if (times_) times_->add("correspondences", rep.ms_correspondences);
  t0 = Clock::now();
  DualProposal dual(params_.dual, obs_);
  dual.generate(corr, rng_);
  rep.ms_dual = msSince(t0);
  if (times_) times_->add("dual_proposal", rep.ms_dual);
  t0 = Clock::now();
  rep.candidates = static_cast<int>(dual.candidates().size());
  if (!dual.empty()) {
    rep.best_candidate_inliers = dual.best().inliers;
    rep.log_pi = dual.logPi();
  }
  if (!initialized_) {
    if (dual.empty() || dual.best().inliers < params_.init_min_inliers) return rep;
    seedFromDual(dual);
    rep.initialized_now = true;
    rep.particles = static_cast<int>(particles_.size());
    return rep;
  }
  const Eigen::Isometry3d predicted = mean_ * u.delta;
  rep.track_inliers = obs_.score(predicted, corr).inliers;
  if (!dual.empty())
    rep.best_candidate_offset_m = (dual.best().pose.translation() - predicted.translation()).norm();
  const bool in_grace = grace_left_ > 0;
  if (grace_left_ > 0) --grace_left_;
  if (corr.size() < static_cast<size_t>(params_.dual.min_correspondences)) {
    predict(u);
    rep.particles = static_cast<int>(particles_.size());
    return rep;
  }
  // As many new samples as the last resampling kept (KLD-sampling sizes each generation).
  const int N = static_cast<int>(particles_.size());
  const int n_motion = dual.empty() ? N : static_cast<int>(std::lround(params_.mixing_ratio * N));
  const int n_dual = N - n_motion;
  const Matrix6d S = motion_.noiseCovariance(u);
  const Matrix6d L = Eigen::LLT<Matrix6d>(S).matrixL();

  StageTimer proposal_timer(times_, "proposal");
  std::vector<Eigen::Isometry3d> next;
  next.reserve(N);
  const auto parents = lowVarianceResample(weights_, n_motion, rng_);
  for (int i : parents) next.push_back(MotionModel::sample(particles_[i], u, L, rng_));
  for (int j = 0; j < n_dual; ++j) next.push_back(dual.sample(rng_));
  rep.motion_samples = n_motion;
  rep.dual_samples = n_dual;

  // Importance weights on one scale (balance heuristic of the mixture q = phi b + (1-phi) q~):
  //   w(s) = p(y|s) b(s) / (phi b(s) + (1 - phi) q~(s)),  b(s) = p(s | u_t, Bel(s_{t-1})).
  // Where b dominates this is MCL's p(y|s)/phi; where q~ = p(y|s)/pi(y) dominates it is the
  // dual weight pi(y) b(s~)/(1 - phi) of Eq. 5.3.
  std::vector<double> lw(N);
  std::unique_ptr<PropagatedBelief> belief;
  if (n_dual > 0)
    belief.reset(new PropagatedBelief(particles_, weights_, u, S, params_.kde_bandwidth,
                                      params_.kde_max_centers, rng_));
  const double phi = params_.mixing_ratio;
  // Samples near the previous mean rotation share precomputed information matrices.
  const Eigen::Matrix3d R_ref = (mean_ * u.delta).linear();
  const auto W_ref = obs_.informationAt(R_ref, corr);
  const double support_r =
      params_.weight_support_radius + 3 * std::sqrt(std::max(0.0, cov_.topLeftCorner<3, 3>().trace()));
  // log of weight_support_floor x the uniform density over that ball x a cube of rotations.
  const double log_floor = std::log(std::max(1e-300, params_.weight_support_floor)) -
                           std::log(4.0 / 3.0 * M_PI * std::pow(support_r, 3) *
                                    std::pow(2 * params_.cluster_angle, 3));
  proposal_timer.stop();
  StageTimer weights_timer(times_, "weights");
  // Weights in parallel (read-only models; per-particle results, reduced in order below).
  std::vector<int> inl(N, 0);
  std::vector<char> accepted(N, 0);
  parallelFor(N, params_.threads, 64, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
      const bool near_ref =
          Eigen::AngleAxisd(next[i].linear() * R_ref.transpose()).angle() < params_.shared_information_angle;
      const ObservationScore sc = near_ref ? obs_.score(next[i], corr, W_ref) : obs_.score(next[i], corr);
      inl[i] = sc.inliers;
      lw[i] = sc.log_likelihood;
      if (belief) {
        double lb = belief->logDensity(next[i]);
        // Defensive prior near the track: the belief may be confidently a few decimetres off
        // (after unsupported frames); a dual sample within support_r / cluster_angle of the
        // predicted mean that explains at least lost_min_inliers correspondences keeps at
        // least weight_support_floor of a uniform density there (a weaker one can be a local
        // look-alike: office_sparse seed 2, 5 inliers 1.2 m away took the belief 0.5 m off).
        if (i >= n_motion && params_.weight_support_floor > 0 && sc.inliers >= params_.lost_min_inliers &&
            (next[i].translation() - predicted.translation()).norm() < support_r &&
            Eigen::AngleAxisd(next[i].linear() * predicted.linear().transpose()).angle() < params_.cluster_angle)
          lb = std::max(lb, log_floor);
        const double lq = dual.logDensity(next[i]);
        const double hi = std::max(std::log(phi) + lb, std::log(1 - phi) + lq);
        const double lmix = hi + std::log(std::exp(std::log(phi) + lb - hi) +
                                          std::exp(std::log(1 - phi) + lq - hi));
        lw[i] += lb - lmix;
        accepted[i] = i >= n_motion && std::isfinite(lb) && lb - lmix > std::log(1e-6);
      }
      if (!std::isfinite(lw[i])) lw[i] = -std::numeric_limits<double>::infinity();
    }
  });
  for (int i = 0; i < N; ++i) {
    if (i < n_motion) rep.best_particle_inliers = std::max(rep.best_particle_inliers, inl[i]);
    rep.dual_accepted += accepted[i];
    // Support: motion samples, and dual samples near the track (within support_radius plus
    // 3 sigma of the belief's position spread of the predicted mean: a candidate there is
    // evidence for the track, one at a far look-alike place is not).
    if (i < n_motion || (next[i].translation() - predicted.translation()).norm() < support_r)
      rep.best_supported_inliers = std::max(rep.best_supported_inliers, inl[i]);
  }

  // Weight collapse -> lost track -> re-seed from the dual proposal.
  rep.lost = !dual.empty() && dual.best().inliers >= params_.lost_min_inliers &&
             rep.best_particle_inliers < params_.lost_inlier_ratio * dual.best().inliers &&
             (params_.lost_track_max_inliers < 0 ||
              rep.best_particle_inliers <= params_.lost_track_max_inliers);
  if (rep.lost && params_.lost_min_offfloor_inliers > 0) {
    std::vector<Correspondence> off_floor;
    for (const auto& c : corr)
      if (c.P_map.z() > params_.floor_band) off_floor.push_back(c);
    rep.best_candidate_offfloor_inliers =
        off_floor.empty() ? 0 : obs_.score(dual.best().pose, off_floor).inliers;
    rep.lost = rep.best_candidate_offfloor_inliers >= params_.lost_min_offfloor_inliers;
  }
  lost_count_ = rep.lost ? lost_count_ + 1 : 0;
  if (lost_count_ >= params_.lost_frames && in_grace) {
    rep.reseed_suppressed = true;
  } else if (lost_count_ >= params_.lost_frames) {
    seedFromDual(dual);
    rep.reseeded = true;
    rep.particles = static_cast<int>(particles_.size());
    return rep;
  }

  weights_timer.stop();
  if (rep.best_supported_inliers < params_.weight_min_inliers) {
    // Nothing supports any motion sample: the weights would only follow coincidental fits of
    // wrong correspondences. Keep the motion samples (resampled from Bel(s_{t-1}), so the
    // particle count stays) and drop the dual ones.
    rep.unsupported = true;
    if (n_motion > 0) {
      const std::vector<double> uniform(n_motion, 1.0 / n_motion);
      particles_.clear();
      for (int i : lowVarianceResample(uniform, N, rng_)) particles_.push_back(next[i]);
    } else {
      particles_ = next;
    }
    weights_.assign(particles_.size(), 1.0 / particles_.size());
    rep.particles = static_cast<int>(particles_.size());
    estimate();
    rep.ms_filter = msSince(t0);
    return rep;
  }
  StageTimer resample_timer(times_, "resample");
  const auto w = normalizeLogWeights(lw);
  rep.ess = effectiveSampleSize(w);
  const auto idx = kldResample(next, w);
  particles_.clear();
  for (int i : idx) particles_.push_back(next[i]);
  weights_.assign(particles_.size(), 1.0 / particles_.size());
  rep.particles = static_cast<int>(particles_.size());
  resample_timer.stop();
  StageTimer estimate_timer(times_, "estimate");
  estimate();
  estimate_timer.stop();
  rep.ms_filter = msSince(t0);
  return rep;
}

RansacResult SigmaMcl::localizeOnce(const StereoFrame& frame) {
  const auto corr = findCorrespondences(*map_, frame, params_.correspondences);
  return localizeSingleFrame(corr, obs_, params_.ransac, rng_);
}

void SigmaMcl::estimate() {
  const size_t n = particles_.size();
  if (n == 0) return;
  // Densest particle among a systematic subsample (by weight within the cluster gates).
  const double r2 = params_.cluster_radius * params_.cluster_radius;
  // angle(Ra^T Rb) < a  <=>  trace(Ra^T Rb) > 1 + 2 cos(a)  (no acos per pair)
  const double min_trace = 1 + 2 * std::cos(params_.cluster_angle);
  auto near = [&](const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
    return (a.translation() - b.translation()).squaredNorm() < r2 &&
           (a.linear().cwiseProduct(b.linear())).sum() > min_trace;
  };
  const size_t stride = std::max<size_t>(1, n / 64);
  size_t best = 0;
  double best_w = -1;
  for (size_t c = 0; c < n; c += stride) {
    double w = 0;
    for (size_t i = 0; i < n; ++i)
      if (near(particles_[c], particles_[i])) w += weights_[i];
    if (w > best_w) {
      best_w = w;
      best = c;
    }
  }
  const Eigen::Isometry3d& ref = particles_[best];
  const Eigen::Quaterniond qref(ref.linear());
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  double ws = 0;
  std::vector<size_t> members;
  for (size_t i = 0; i < n; ++i) {
    if (!near(ref, particles_[i])) continue;
    members.push_back(i);
    const double w = weights_[i];
    t += w * particles_[i].translation();
    Eigen::Quaterniond q(particles_[i].linear());
    if (q.dot(qref) < 0) q.coeffs() *= -1;
    Q += w * q.coeffs() * q.coeffs().transpose();
    ws += w;
  }
  t /= ws;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(Q);
  Eigen::Quaterniond qm;
  qm.coeffs() = es.eigenvectors().col(3);
  qm.normalize();
  mean_.setIdentity();
  mean_.linear() = qm.toRotationMatrix();
  mean_.translation() = t;
  cov_.setZero();
  for (size_t i : members) {
    Vector6d v;
    v.head<3>() = particles_[i].translation() - t;
    const Eigen::AngleAxisd aa(particles_[i].linear() * mean_.linear().transpose());
    v.tail<3>() = aa.angle() * aa.axis();
    cov_ += weights_[i] * v * v.transpose();
  }
  cov_ /= ws;
}

}  // namespace mcl
}  // namespace sigma
