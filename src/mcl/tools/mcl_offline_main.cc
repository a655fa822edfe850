// mcl_offline: sigma-MCL over a bag at full CPU speed (SIFT stereo matching, visual odometry
// with the wheel-odometry fallback, the filter), writing the mean-pose trajectory.
//
//   rosrun sigma_robot mcl_offline --bag BAG --map DIR --out-traj mcl.tum [--particles 500]
//       [--init global|x,y,yaw] [--kidnap-at FRAME] [--kidnap-skip N] [--seed N]
//       [--mixing-ratio 0.8] [--every N] [--max-frames N] [--gt-out gt.tum] [--kd-checks 16]
//       [--threads 0]
//
// --start-frame S: begin at the bag's S-th stereo pair (frame numbers in --log stay the bag's;
// to replay one segment of a long run). --kd-checks: leaves visited per query in the map's kd-trees (FLANN; more = closer to exact).
//
// --init global (default): the first frame with enough map correspondences seeds the particles
// from the dual proposal; x,y,yaw: the base_link pose in the map (particles around it).
// --kidnap-at K: at frame K the camera is carried --kidnap-skip frames (default 60) further
// along the bag while the filter is told it did not move (VO is reset): its belief is then
// confidently wrong and it must notice and re-localize.
// Output: one TUM line per processed frame once the filter is initialized (mean pose of the
// left camera optical frame in the map); a progress bar on stderr; one JSON line on stdout:
//   {"frames":..,"ms_per_update_mean":..,"ms_per_update_p95":..,"features_ms":..,"vo_ms":..,
//    "initialized_frame":..,"reseeds":..,"vo_failures":..,"kidnap_frame":..}
// ms_per_update excludes SIFT extraction/stereo matching and VO.
// The bag's messages go through the nodelets' own front-end classes: VoFrontEnd (vo/odom: VO
// bridged and fused with the wheel odometry; --no-wheel: VO alone) and FilterFrontEnd (what
// the sigma_mcl nodelet does with vo/odom, odom and stereo/features: pairing, fallback,
// --update-min-d / --update-min-a gating).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/ros/bag_stereo_reader.h"
#include "common/tum_io.h"
#include "features/ros/stereo_info_geometry.h"
#include "features/sift_stereo_matcher.h"
#include "features/sift_stereo_param_table.h"
#include "mcl/sigma_mcl.h"
#include "common/cli_args.h"
#include "common/offline_tools.h"
#include "odometry/filter_front_end.h"
#include "odometry/ros/vo_odom_msgs.h"
#include "odometry/vo_front_end.h"
#include "odometry/vo_param_table.h"

namespace {
const char* kUsage =
    "usage: mcl_offline --bag BAG --map DIR --out-traj mcl.tum [--particles 500]\n"
    "       [--init global|x,y,yaw] [--kidnap-at FRAME] [--kidnap-skip N] [--seed N]\n"
    "       [--mixing-ratio 0.8] [--every N] [--max-frames N] [--gt-out gt.tum]\n"
    "       [--kd-checks 16] [--threads 0 (all cores)] [--no-wheel] [--no-fuse]\n"
    "       [--update-min-d M] [--update-min-a RAD] [--log updates.csv]\n"
    "       [--lost-frames 10] [--lost-min-inliers 10] [--lost-inlier-ratio 0.5]\n"
    "       [--lost-track-max-inliers -1] [--lost-min-offfloor-inliers 6] [--init-min-inliers 10] [--start-frame 0]\n"
    "       [--weight-min-inliers 2] [--weight-support-radius 0.5]\n"
    "       [--weight-support-floor 0.01] [--params YAML]... (sift_stereo, visual_odometry\n"
    "       sections: the platform files the nodelets load, e.g. params/wheel_odometry.yaml)\n";
constexpr int kDefaultMapChecks = 16;
}

int main(int argc, char** argv) {
  using namespace sigma;
  std::string bag, map_dir, out, gt_out, log_path, init = "global";
  int kidnap_at = -1, kidnap_skip = 60, every = 1, max_frames = 0, start_frame = 0;
  DescriptorIndexParams index;
  index.checks = kDefaultMapChecks;
  mcl::MclParams params;
  MotionSourceParams msp;
  FilterFrontEndParams ffp;
  SiftStereoParams fp;
  VisualOdometryParams vp;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--bag") bag = value();
      else if (a == "--map") map_dir = value();
      else if (a == "--out-traj") out = value();
      else if (a == "--gt-out") gt_out = value();
      else if (a == "--particles") params.particles = std::stoi(value());
      else if (a == "--mixing-ratio") params.mixing_ratio = std::stod(value());
      else if (a == "--init") init = value();
      else if (a == "--kidnap-at") kidnap_at = std::stoi(value());
      else if (a == "--kidnap-skip") kidnap_skip = std::stoi(value());
      else if (a == "--seed") params.seed = std::stoull(value());
      else if (a == "--kd-checks") index.checks = std::stoi(value());
      else if (a == "--threads")
        params.threads = params.correspondences.threads = params.dual.threads = std::stoi(value());
      else if (a == "--every") every = std::max(1, std::stoi(value()));
      else if (a == "--no-wheel") msp.use_wheel = false;
      else if (a == "--no-fuse") msp.fuse = false;
      else if (a == "--params") {
        const ParamTable ft = siftStereoParamTable(&fp);
        const ParamTable vt = visualOdometryParamTable(&vp, &msp);
        applyParamFile(value(), {&ft, &vt});
      }
      else if (a == "--update-min-d") ffp.update_min_d = std::stod(value());
      else if (a == "--update-min-a") ffp.update_min_a = std::stod(value());
      else if (a == "--max-frames") max_frames = std::stoi(value());
      else if (a == "--start-frame") start_frame = std::max(0, std::stoi(value()));
      else if (a == "--log") log_path = value();
      else if (a == "--lost-frames") params.lost_frames = std::stoi(value());
      else if (a == "--lost-min-inliers") params.lost_min_inliers = std::stoi(value());
      else if (a == "--lost-inlier-ratio") params.lost_inlier_ratio = std::stod(value());
      else if (a == "--lost-track-max-inliers") params.lost_track_max_inliers = std::stoi(value());
      else if (a == "--lost-min-offfloor-inliers") params.lost_min_offfloor_inliers = std::stoi(value());
      else if (a == "--init-min-inliers") params.init_min_inliers = std::stoi(value());
      else if (a == "--weight-min-inliers") params.weight_min_inliers = std::stoi(value());
      else if (a == "--weight-support-radius") params.weight_support_radius = std::stod(value());
      else if (a == "--weight-support-floor") params.weight_support_floor = std::stod(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (bag.empty() || map_dir.empty() || out.empty())
      throw std::invalid_argument("--bag, --map and --out-traj are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcl_offline: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    auto map = mcl::LandmarkMap::load(map_dir, index);
    BagStereoReader reader(bag);
    // Rectified or raw camera (features/ros/stereo_info_geometry.h), as the nodelets do.
    const StereoInfoGeometry geo = stereoGeometryFromInfo(
        reader.leftInfo(), reader.rightInfo(), RectifiedMode::kAuto,
        "bag " + bag + ", topics /stereo/left/camera_info and /stereo/right/camera_info");
    const StereoCamera cam = geo.camera;
    const Eigen::Isometry3d T_base_cam = reader.baseToCamera();
    const std::vector<StampedPose> gt = reader.groundTruthCamera();
    const SiftStereoMatcher matcher(fp);
    vp.essential.seed = static_cast<unsigned>(params.seed);
    VoFrontEnd vo(cam, vp, msp);
    vo.visualOdometry().setRectification(geo.R1);  // motion in the raw left optical frame
    ffp.source.use_wheel = msp.use_wheel;
    ffp.source.wheel.alpha1 = params.motion.alpha1;  // as the nodelet
    ffp.source.wheel.alpha2 = params.motion.alpha2;
    ffp.source.wheel.alpha3 = params.motion.alpha3;
    ffp.source.wheel.alpha4 = params.motion.alpha4;
    FilterFrontEnd front(ffp);
    mcl::SigmaMcl filter(map, params);
    if (init != "global") {
      double x, y, yaw;
      char c1, c2;
      std::istringstream in(init);
      if (!(in >> x >> c1 >> y >> c2 >> yaw) || c1 != ',' || c2 != ',')
        throw std::invalid_argument("--init expects 'global' or x,y,yaw (got '" + init + "')");
      Matrix6d C = Matrix6d::Zero();
      C.diagonal() << 0.01, 0.01, 1e-4, 3e-4, 3e-4, 0.003;
      filter.initializeAround(poseFromXYYaw(x, y, yaw) * T_base_cam, C);
    }
    size_t n = reader.size();
    if (max_frames > 0) n = std::min(n, static_cast<size_t>(start_frame + max_frames) * every);
    if (n == 0) throw std::runtime_error(bag + ": no synchronized stereo pairs");
    std::vector<StampedPose> traj, gt_traj;
    std::FILE* log = nullptr;
    if (!log_path.empty()) {
      log = std::fopen(log_path.c_str(), "w");
      if (!log) throw std::runtime_error("cannot write --log " + log_path);
      std::fprintf(log, "frame,stamp,correspondences,candidates,best_candidate_inliers,"
                        "best_particle_inliers,truth_inliers,lost,reseeded,particles,err_m,"
                        "err_heading_deg,track_inliers,best_candidate_offset_m,ess,unsupported\n");
    }
    const mcl::ObservationModel log_obs(params.observation);
    std::vector<double> update_ms;
    double features_ms = 0, vo_ms = 0, corr_ms = 0, dual_ms = 0, filter_ms = 0;
    int frames = start_frame, initialized_frame = -1, reseeds = 0, vo_failures = 0, kidnap_frame = -1;
    std::string last_extra;
    bool kidnapped_now = false;
    for (size_t i = static_cast<size_t>(start_frame) * every; i < n; i += every) {
      if (kidnap_at >= 0 && frames == kidnap_at && kidnap_frame < 0) {
        i += static_cast<size_t>(kidnap_skip) * every;
        if (i >= n) break;
        kidnap_frame = frames;
        kidnapped_now = true;
        vo.reset();
        front.reset();
      }
      const BagStereoPair pair = reader.pair(i);
      auto t0 = std::chrono::steady_clock::now();
      StereoFrame frame = matchStereoPair(matcher, geo, pair.left, pair.right);
      frame.stamp = pair.stamp;
      features_ms += msSince(t0);
      t0 = std::chrono::steady_clock::now();
      const Eigen::Isometry3d* odom = pair.has_odom ? &pair.odom_base : nullptr;
      const VoFrameResult v = vo.process(frame, odom, T_base_cam);
      vo_ms += msSince(t0);
      if (!v.vo.ok() && v.vo.status != MotionEstimate::Status::kNoPrevious) ++vo_failures;
      if (v.sample.published) front.addVo(sigma::asPublished(v.sample));  // as a subscriber sees it
      front.addFrame(frame, odom, T_base_cam);
      const bool last = i + every >= n;
      front.setAlwaysUpdate(!filter.initialized());
      for (FilterStep& st : front.poll(last ? -1.0 : pair.stamp)) {
        mcl::MotionInput u = mcl::unknownMotion(params.motion);
        if (st.motion.ok()) {
          u.source = st.motion.source == "wheel" ? mcl::MotionInput::Source::kWheel
                                                 : mcl::MotionInput::Source::kVisual;
          u.delta = st.motion.delta;
          u.covariance = st.motion.covariance;
        }
        if (kidnapped_now) {  // the filter is told nothing happened
          u = mcl::MotionInput();
          u.source = mcl::MotionInput::Source::kVisual;
          u.covariance = Matrix6d::Identity() * 1e-6;
          kidnapped_now = false;
        }
        ++frames;
        if (!st.update) continue;
        t0 = std::chrono::steady_clock::now();
        const auto rep = filter.update(st.frame, u);
        front.setAlwaysUpdate(!filter.initialized());
        update_ms.push_back(msSince(t0));
        corr_ms += rep.ms_correspondences;
        dual_ms += rep.ms_dual;
        filter_ms += rep.ms_filter;
        reseeds += rep.reseeded;
        if (rep.initialized_now && initialized_frame < 0) initialized_frame = frames - 1;
        const double stamp = st.frame.stamp;
        if (filter.initialized()) {
          traj.push_back({stamp, filter.meanPose()});
          if (const StampedPose* g = poseAt(gt, stamp)) gt_traj.push_back(*g);
        }
        if (log) {  // one row per update; truth_inliers: correspondences the true pose explains
          const StampedPose* g = poseAt(gt, stamp);
          int truth_inliers = -1;
          double err = NAN, err_deg = NAN;
          if (g) {
            truth_inliers = log_obs.score(g->pose, mcl::findCorrespondences(
                                                       *map, st.frame, params.correspondences)).inliers;
            if (filter.initialized()) {
              err = (filter.meanPose().translation() - g->pose.translation()).norm();
              const Eigen::Vector3d a = filter.meanPose().linear().col(2), b = g->pose.linear().col(2);
              err_deg = std::abs(std::atan2(a.y() * b.x() - a.x() * b.y(), a.x() * b.x() + a.y() * b.y())) * 180 / M_PI;
            }
          }
          std::fprintf(log, "%d,%.6f,%d,%d,%d,%d,%d,%d,%d,%d,%.4f,%.3f,%d,%.3f,%.1f,%d\n", frames - 1, stamp,
                       rep.correspondences, rep.candidates, rep.best_candidate_inliers,
                       rep.best_particle_inliers, truth_inliers, rep.lost ? 1 : 0,
                       rep.reseeded || rep.initialized_now ? 1 : 0, rep.particles, err, err_deg,
                       rep.track_inliers, rep.best_candidate_offset_m, rep.ess, rep.unsupported ? 1 : 0);
        }
        last_extra = std::to_string(rep.correspondences) + " matches";
        if (const StampedPose* g = poseAt(gt, stamp); g && filter.initialized()) {
          char buf[64];
          std::snprintf(buf, sizeof buf, ", err %.2f m", (filter.meanPose().translation() - g->pose.translation()).norm());
          last_extra += buf;
        }
      }
      progressBar("mcl_offline", std::min(i + every, n), n, last_extra + "     ");
    }
    std::fprintf(stderr, "\n");
    if (log) std::fclose(log);
    writeTum(out, traj);
    if (!gt_out.empty() && !gt_traj.empty()) writeTum(gt_out, gt_traj);
    std::string sources;
    for (const auto& [k, c] : front.sources())
      if (k != "first") sources += (sources.empty() ? "\"" : ",\"") + k + "\":" + std::to_string(c);
    std::vector<double> sorted = update_ms;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double v : update_ms) mean += v / std::max<size_t>(1, update_ms.size());
    const double p95 = sorted.empty() ? 0 : sorted[std::min(sorted.size() - 1, size_t(0.95 * sorted.size()))];
    std::printf("{\"frames\":%d,\"ms_per_update_mean\":%.3f,\"ms_per_update_p95\":%.3f,"
                "\"features_ms\":%.2f,\"vo_ms\":%.2f,\"initialized_frame\":%d,\"reseeds\":%d,"
                "\"vo_failures\":%d,\"kidnap_frame\":%d,\"particles\":%d,"
                "\"ms_correspondences\":%.3f,\"ms_dual_proposal\":%.3f,\"ms_filter\":%.3f,"
                "\"sources\":{%s},\"dropped\":%d}\n",
                frames - start_frame, mean, p95, features_ms / std::max(1, frames - start_frame), vo_ms / std::max(1, frames - start_frame),
                initialized_frame, reseeds, vo_failures, kidnap_frame, params.particles,
                corr_ms / std::max(1, frames - start_frame), dual_ms / std::max(1, frames - start_frame),
                filter_ms / std::max(1, frames - start_frame), sources.c_str(), front.droppedFrames());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nmcl_offline: %s\n", e.what());
    return 1;
  }
  return 0;
}
