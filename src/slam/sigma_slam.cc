#include "slam/sigma_slam.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "common/parallel_for.h"

namespace sigma {
namespace slam {

// Particles per thread of the parallel loops: a particle's weight or EKF updates take tens of
// microseconds, about what starting a thread costs (common/parallel_for.h).
constexpr int kMinParticlesPerThread = 16;

// Trajectories are persistent linked lists shared between particles (resampling copies a
// pointer). The destructor unlinks iteratively so that long chains cannot overflow the stack.
struct SigmaSlam::TrajNode {
  double stamp = 0;
  Eigen::Isometry3d pose;
  std::shared_ptr<TrajNode> parent;
  ~TrajNode() {
    std::shared_ptr<TrajNode> p = std::move(parent);
    while (p && p.use_count() == 1) p = std::move(p->parent);
  }
};

SigmaSlam::SigmaSlam(const SlamParams& params, const Eigen::Isometry3d& T_map_cam0)
    : params_(params), rng_(params.seed), catalog_(params.association) {
  const int n = std::max(1, params_.particles);
  particles_.resize(n);
  for (auto& p : particles_) p.pose = T_map_cam0;
  plane_z_ = (T_map_cam0 * params_.base_to_cam.inverse()).translation().z();
}

SigmaSlam::~SigmaSlam() = default;

void SigmaSlam::setParams(const SlamParams& p) {
  const int n = params_.particles;
  const uint64_t seed = params_.seed;
  const Eigen::Isometry3d bc = params_.base_to_cam;
  params_ = p;
  params_.particles = n;
  params_.seed = seed;
  params_.base_to_cam = bc;
}

Eigen::Isometry3d SigmaSlam::projectPlanar(const Eigen::Isometry3d& T) const {
  const Eigen::Isometry3d B = T * params_.base_to_cam.inverse();
  const Eigen::Vector3d fwd = B.linear().col(0);
  Eigen::Isometry3d P = poseFromXYYaw(B.translation().x(), B.translation().y(),
                                      std::atan2(fwd.y(), fwd.x()));
  P.translation().z() = plane_z_;
  return P * params_.base_to_cam;
}

StepReport SigmaSlam::process(const StereoFrame& frame, const MotionEstimate& vo, bool has_odom,
                              const Eigen::Isometry3d& odom_base) {
  StepReport r;
  r.frame = frame_;
  r.features = static_cast<int>(frame.features.size());
  const double t = frame.stamp;

  // Data association by descriptor (the same for every particle).
  StageTimer assoc_timer(times_, "associate");
  const Association a = catalog_.associate(frame.features);
  std::vector<Correspondence> z;
  int old = 0;
  for (size_t j = 0; j < frame.features.size(); ++j) {
    if (a.landmark[j] < 0) continue;
    const StereoFeature& f = frame.features[j];
    z.push_back({f.P, params_.observation_cov_scale * f.C, static_cast<uint32_t>(a.landmark[j]),
                 static_cast<int>(j)});
    if (t - catalog_.info(a.landmark[j]).last_seen > params_.old_age) ++old;
  }
  r.matches = static_cast<int>(z.size());
  r.old_share = z.empty() ? 0.0 : double(old) / z.size();
  assoc_timer.stop();

  if (frame_ > 0) {
    // Motion model: VO, else wheel odometry, else identity with a wide spread.
    StageTimer proposal_timer(times_, "proposal");
    Eigen::Isometry3d delta = Eigen::Isometry3d::Identity();
    Matrix6d cov = Matrix6d::Zero();
    if (vo.ok()) {
      delta = vo.delta;
      cov = params_.motion_cov_scale * vo.covariance;
      r.motion_source = vo.source.empty() ? "vo" : vo.source;  // odometry/motion_source.h
    } else if (has_odom && have_prev_odom_) {
      const MotionEstimate m = motionFromWheelOdometry(prev_odom_.inverse() * odom_base,
                                                       params_.base_to_cam, params_.odom_noise);
      delta = m.delta;
      cov = m.covariance;
      r.motion_source = "odom";
    } else {
      cov.diagonal() << Eigen::Vector3d::Constant(params_.lost_sigma_rot * params_.lost_sigma_rot),
          Eigen::Vector3d::Constant(params_.lost_sigma_trans * params_.lost_sigma_trans);
      r.motion_source = "none";
    }
    const MotionModel motion(delta, cov);

    // q_global against the most likely particle's map (Algorithm 4).
    double phi = params_.mixture ? mixingRatio(r.old_share, params_.old_share_threshold,
                                               params_.max_mixing_ratio)
                                 : 0.0;
    {
      const Eigen::Isometry3d pred = particles_[best_].pose * delta;
      int inl = 0;
      for (const Correspondence& c : z)
        inl += correspondenceMahalanobis2(pred, c.P_local, c.C_local,
                                          particles_[best_].map.get(c.landmark)) <
               params_.max_innovation;
      r.inlier_share = z.empty() ? 1.0 : double(inl) / z.size();
      if (params_.mixture && r.inlier_share < params_.lost_inlier_share &&
          static_cast<int>(z.size()) >= params_.global.min_correspondences)
        phi = params_.max_mixing_ratio;
    }
    GlobalProposal global;
    if (phi > 0 && !global.build(z, particles_[best_].map, params_.global, rng_)) phi = 0;
    r.phi = phi;
    if (phi > 0) {
      int inl = 0;
      for (const Correspondence& c : z)
        inl += correspondenceMahalanobis2(global.mean(), c.P_local, c.C_local,
                                          particles_[best_].map.get(c.landmark)) <
               params_.max_innovation;
      r.global_inlier_share = double(inl) / z.size();
      // Optional gate (issue #10): q_global only where it explains this frame's
      // correspondences better than the motion prediction does (ambiguous or few
      // correspondences on sparse / repetitive walls give confident wrong global poses).
      if (params_.mixture_needs_better_fit && r.global_inlier_share <= r.inlier_share) {
        phi = 0;
        r.global_rejected = true;
      }
    }
    r.phi = phi;
    r.mixture_used = phi > 0;

    // Sampling is sequential (one seeded generator); the weights are computed in parallel
    // (sleeping threads, not an OpenMP team: its spinning workers made the filter slower
    // than one thread on the shared 2-core machine, bench/slam_filter_bench.cc).
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const int n = static_cast<int>(particles_.size());
    std::vector<Eigen::Isometry3d> prev(n);
    for (int i = 0; i < n; ++i) {
      Particle& p = particles_[i];
      prev[i] = p.pose;
      Eigen::Isometry3d s = (phi > 0 && u01(rng_) < phi) ? global.sample(rng_)
                                                         : motion.sample(prev[i], rng_);
      p.pose = params_.planar ? projectPlanar(s) : s;
    }
    proposal_timer.stop();
    StageTimer weights_timer(times_, "weights");
    const size_t nz = z.size();
    gate_pass_.resize(static_cast<size_t>(n) * nz);
    gate_row_.resize(n);
    parallelFor(n, params_.threads, kMinParticlesPerThread, [&](int i0, int i1) {
      for (int i = i0; i < i1; ++i) {
        Particle& p = particles_[i];
        // observationLogLikelihood(), keeping the distances for the EKF gate.
        char* pass = gate_pass_.data() + static_cast<size_t>(i) * nz;
        double ll = 0;
        for (size_t k = 0; k < nz; ++k) {
          const Correspondence& c = z[k];
          const double m2 =
              correspondenceMahalanobis2(p.pose, c.P_local, c.C_local, p.map.get(c.landmark));
          ll += -0.5 * std::min(params_.max_innovation, m2);
          pass[k] = !(m2 > params_.ekf_gate);
        }
        gate_row_[i] = i;
        p.log_w += phi > 0 ? mixtureLogWeight(ll, motion.logDensity(prev[i], p.pose),
                                              global.logDensity(p.pose), phi)
                           : ll;
      }
    });
  } else {
    r.motion_source = "first";
  }
  if (has_odom) {
    prev_odom_ = odom_base;
    have_prev_odom_ = true;
  }

  // Normalise (underflow-safe), pick the most likely particle, resample if degenerate.
  StageTimer resample_timer(times_, "resample");
  std::vector<double> lw;
  for (const auto& p : particles_) lw.push_back(p.log_w);
  const std::vector<double> w = normalizeLogWeights(lw);
  double s2 = 0;
  for (double v : w) s2 += v * v;
  r.n_eff = 1.0 / s2;
  best_ = std::max_element(w.begin(), w.end()) - w.begin();
  {
    int inl = 0;
    for (const Correspondence& c : z)
      inl += correspondenceMahalanobis2(particles_[best_].pose, c.P_local, c.C_local,
                                        particles_[best_].map.get(c.landmark)) <
             params_.max_innovation;
    r.best_inlier_share = z.empty() ? 1.0 : double(inl) / z.size();
  }
  if (r.n_eff < params_.resample_threshold * particles_.size()) {
    resample(w);
    r.resampled = true;
  } else {
    // Keep the log weights bounded: shift so that the best is 0.
    const double shift = particles_[best_].log_w;
    for (auto& p : particles_) p.log_w -= shift;
  }

  resample_timer.stop();
  StageTimer map_timer(times_, "map_update");
  updateMaps(frame, a, z, &r);
  gate_row_.clear();
  for (auto& p : particles_) {
    auto node = std::make_shared<TrajNode>();
    node->stamp = t;
    node->pose = p.pose;
    node->parent = std::move(p.traj);
    p.traj = std::move(node);
  }
  ++frame_;
  return r;
}

void SigmaSlam::resample(const std::vector<double>& w) {
  // Systematic (low-variance) resampling; the copies share maps and trajectories.
  const size_t n = particles_.size();
  std::uniform_real_distribution<double> u(0.0, 1.0 / n);
  const double start = u(rng_);
  std::vector<Particle> next;
  next.reserve(n);
  std::vector<int> parents(gate_row_.empty() ? 0 : n);
  double c = w[0];
  size_t i = 0, new_best = 0;
  for (size_t m = 0; m < n; ++m) {
    const double target = start + double(m) / n;
    while (target > c && i + 1 < n) c += w[++i];
    if (i == best_) new_best = m;
    if (!gate_row_.empty()) parents[m] = gate_row_[i];
    next.push_back(particles_[i]);
    next.back().log_w = 0;
  }
  particles_.swap(next);
  gate_row_.swap(parents);
  best_ = new_best;
}

void SigmaSlam::updateMaps(const StereoFrame& frame, const Association& a,
                           const std::vector<Correspondence>& z, StepReport* r) {
  const double t = frame.stamp;
  // EKF update of the matched landmarks, gated per particle. Particles are updated in
  // parallel: a particle only writes nodes it owns alone (use_count() == 1 cannot change
  // while other particles only drop references), and copies the shared ones first.
  const int n = static_cast<int>(particles_.size());
  // Gate decisions from the weights of this frame (each landmark is in z at most once, so the
  // earlier updates of this loop do not change them).
  const bool cached = gate_row_.size() == particles_.size() && !z.empty() &&
                      gate_pass_.size() >= particles_.size() * z.size();
  parallelFor(n, params_.threads, kMinParticlesPerThread, [&](int i0, int i1) {
    for (int i = i0; i < i1; ++i) {
      Particle& p = particles_[i];
      const char* pass =
          cached ? gate_pass_.data() + static_cast<size_t>(gate_row_[i]) * z.size() : nullptr;
      for (size_t k = 0; k < z.size(); ++k) {
        const Correspondence& c = z[k];
        if (pass ? !pass[k]
                 : correspondenceMahalanobis2(p.pose, c.P_local, c.C_local,
                                              p.map.get(c.landmark)) > params_.ekf_gate)
          continue;
        updateLandmark(p.pose, c.P_local, c.C_local, &p.map.mutate(c.landmark));
      }
    }
  });
  for (const Correspondence& c : z) catalog_.markSeen(c.landmark, t, frame_);

  // New landmarks: unmatched, unambiguous, stable (near enough, well enough triangulated).
  std::vector<int> added;
  for (size_t j = 0; j < frame.features.size(); ++j) {
    if (a.landmark[j] >= 0 || a.ambiguous[j]) continue;
    const StereoFeature& f = frame.features[j];
    if (!f.P.allFinite() || !f.C.allFinite() || f.P.z() <= 0 || f.P.z() > params_.max_new_depth)
      continue;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(f.C, Eigen::EigenvaluesOnly);
    if (es.eigenvalues().minCoeff() <= 0 ||
        std::sqrt(es.eigenvalues().maxCoeff()) > params_.max_new_sigma)
      continue;
    catalog_.add(f, t, frame_);
    added.push_back(static_cast<int>(j));
  }
  if (!added.empty())
    parallelFor(n, params_.threads, kMinParticlesPerThread, [&](int i0, int i1) {
      for (int i = i0; i < i1; ++i)
        for (int j : added)
          particles_[i].map.push_back(initLandmark(
              particles_[i].pose, frame.features[j].P,
              params_.observation_cov_scale * frame.features[j].C));
    });
  r->new_landmarks = static_cast<int>(added.size());
  r->pruned = catalog_.prune(frame_, params_.prune_window);
}

Eigen::Isometry3d SigmaSlam::bestPose() const { return particles_[best_].pose; }

std::vector<Eigen::Isometry3d> SigmaSlam::particlePoses() const {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : particles_) out.push_back(p.pose);
  return out;
}

std::vector<double> SigmaSlam::weights() const {
  std::vector<double> lw;
  for (const auto& p : particles_) lw.push_back(p.log_w);
  return normalizeLogWeights(lw);
}

double SigmaSlam::poseEntropy() const {
  const std::vector<double> w = weights();
  const Eigen::Isometry3d ref = particles_[best_].pose;
  std::vector<Vector6d> x;
  Vector6d mu = Vector6d::Zero();
  for (size_t i = 0; i < particles_.size(); ++i) {
    x.push_back(wrapAngles(rpyXyzFromPose(ref.inverse() * particles_[i].pose)));
    mu += w[i] * x.back();
  }
  Matrix6d cov = Matrix6d::Identity() * 1e-12;
  for (size_t i = 0; i < x.size(); ++i) cov += w[i] * (x[i] - mu) * (x[i] - mu).transpose();
  return 0.5 * std::log(std::pow(2 * M_PI * M_E, 6) * std::max(1e-300, cov.determinant()));
}

std::vector<StampedPose> SigmaSlam::bestTrajectory() const {
  std::vector<StampedPose> out;
  for (const TrajNode* n = particles_[best_].traj.get(); n; n = n->parent.get())
    out.push_back({n->stamp, n->pose});
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<Landmark> SigmaSlam::bestMap() const {
  std::vector<Landmark> out;
  const SharedLandmarkMap& m = particles_[best_].map;
  for (uint32_t id = 0; id < catalog_.size(); ++id) {
    const LandmarkInfo& li = catalog_.info(id);
    if (!li.alive || static_cast<int>(li.observations) < params_.min_observations_to_save) continue;
    Landmark l;
    const LandmarkEstimate& e = m.get(id);
    l.P = e.P;
    l.C = e.C;
    l.scale = li.scale;
    l.orientation = li.orientation;
    l.descriptor = li.descriptor;
    l.observations = li.observations;
    l.last_seen = li.last_seen;
    out.push_back(l);
  }
  return out;
}

size_t SigmaSlam::mapBytes() const {
  std::vector<const SharedLandmarkMap*> maps;
  for (const auto& p : particles_) maps.push_back(&p.map);
  return SharedLandmarkMap::uniqueBytes(maps);
}

}  // namespace slam
}  // namespace sigma
