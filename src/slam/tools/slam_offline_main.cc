// slam_offline: SIFT stereo front end + visual odometry + σSLAM over a bag at full CPU speed.
//
//   rosrun sigma_robot slam_offline (--bag BAG | --folder DIR) [--params YAML]... [--rate HZ]
//       [--particles 500] [--proposal mixture|standard]
//       [--seed N] --out-traj slam.tum [--out-map DIR] [--gt-out gt.tum] [--max-frames N]
//       [--every N] [--old-age S] [--planar|--no-planar] [--no-anchor] [--max-keypoints N]
//       [--start-pose x,y,yaw_deg] [--linear-update M] [--angular-update RAD] [--temporal-update S]
//
// --linear-update / --angular-update / --temporal-update: the sigma_slam nodelet's gmapping-style
// gates (~linearUpdate, ~angularUpdate, ~temporalUpdate; FilterFrontEnd): the filter updates once
// the camera moved / turned that much or that much time passed; 0 / 0 (default): every frame. The
// trajectory then has a row per update; "updates" in the JSON counts them.
//
// --folder, --rate and --params as vo_offline (features/ros/stereo_input.h; sections
// sift_stereo, visual_odometry and sigma_slam of params/*.yaml).
//
// Writes the most likely particle's trajectory (left camera optical frame in the map frame,
// TUM, one row per frame) and, with --out-map, the map directory (docs/map_format.md). With
// ground truth in the bag (simulator) the map frame is anchored at the ground-truth pose of
// the first frame (so the grid is in the world frame); otherwise, and with --no-anchor, the
// map frame is the odom frame at the first frame. --start-pose x,y,yaw_deg gives the base's known
// pose in the map at the first frame instead (a robot started on a marked spot; it overrides the
// ground-truth anchor). Progress on stderr; one JSON line on stdout:
//   {"frames","ms_per_frame_mean","ms_per_frame_p95","landmarks","peak_rss_mb",...,
//    "sources":{"fused":..,"wheel":..,...}}
// The bag's messages go through the nodelets' own front-end classes: VoFrontEnd (what the
// visual_odometry nodelet publishes on vo/odom: VO bridged and fused with the wheel odometry,
// --no-wheel: VO alone, --no-fuse: wheels only when VO fails) and FilterFrontEnd (what the
// sigma_slam nodelet does with vo/odom, odom and stereo/features).
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/cli_args.h"
#include "common/offline_tools.h"
#include "common/ros/bag_stereo_reader.h"
#include "common/tum_io.h"
#include "features/ros/stereo_info_geometry.h"
#include "features/ros/stereo_input.h"
#include "features/sift_stereo_param_table.h"
#include "odometry/vo_param_table.h"
#include "slam/slam_param_table.h"
#include "features/sift_stereo_matcher.h"
#include "odometry/filter_front_end.h"
#include "odometry/ros/vo_odom_msgs.h"
#include "odometry/vo_front_end.h"
#include "slam/dense_mapper.h"
#include "slam/map_io.h"
#include "slam/sigma_slam.h"

namespace {

const char* kUsage =
    "usage: slam_offline (--bag BAG | --folder DIR) [--params YAML]... [--rate HZ] [--particles 500] [--proposal mixture|standard] [--seed N]\n"
    "       --out-traj slam.tum [--out-map DIR] [--gt-out gt.tum] [--max-frames N] [--every N]\n"
    "       [--old-age S] [--planar|--no-planar] [--no-anchor] [--start-pose x,y,yaw_deg] [--max-keypoints N] [--log report.csv]\n       [--obs-cov-scale F] [--motion-cov-scale F]\n"
    "       [--linear-update M] [--angular-update RAD] [--temporal-update S]  (gmapping's update gates; default: every frame)\n";

}  // namespace

int main(int argc, char** argv) {
  std::string bag, folder, out_traj, out_map, gt_out, log_path;
  double rate = 0;
  int every = 1, max_frames = 0;
  bool anchor = true;
  std::vector<double> start_pose;  // x, y, yaw [deg] of base_link in the map at the first frame
  sigma::slam::SlamParams sp;
  sp.planar = true;  // as the nodelet (cfg/SigmaSlam.cfg): a wheeled robot; --no-planar or a
                     // params file with `planar: false` (params/kitti.yaml) for 6-DoF motion
  sigma::SiftStereoParams fp;
  sigma::VisualOdometryParams vp;
  sigma::MotionSourceParams msp;
  double linear_update = 0, angular_update = 0, temporal_update = -1;  // gmapping's gates
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--bag") bag = value();
      else if (a == "--folder") folder = value();
      else if (a == "--rate") rate = std::stod(value());
      else if (a == "--params") {
        const sigma::ParamTable ft = sigma::siftStereoParamTable(&fp);
        const sigma::ParamTable vt = sigma::visualOdometryParamTable(&vp, &msp);
        const sigma::ParamTable st = sigma::slam::slamParamTable(&sp);
        sigma::applyParamFile(value(), {&ft, &vt, &st});
      }
      else if (a == "--out-traj") out_traj = value();
      else if (a == "--out-map") out_map = value();
      else if (a == "--gt-out") gt_out = value();
      else if (a == "--log") log_path = value();
      else if (a == "--particles") sp.particles = std::stoi(value());
      else if (a == "--proposal") {
        const std::string v = value();
        if (v != "mixture" && v != "standard")
          throw std::invalid_argument("--proposal must be mixture or standard, not " + v);
        sp.mixture = v == "mixture";
      } else if (a == "--seed") sp.seed = std::stoull(value());
      else if (a == "--max-frames") max_frames = std::stoi(value());
      else if (a == "--every") every = std::max(1, std::stoi(value()));
      else if (a == "--old-age") sp.old_age = std::stod(value());
      else if (a == "--planar") sp.planar = true;
      else if (a == "--no-planar") sp.planar = false;
      else if (a == "--obs-cov-scale") sp.observation_cov_scale = std::stod(value());
      else if (a == "--motion-cov-scale") sp.motion_cov_scale = std::stod(value());
      else if (a == "--no-anchor") anchor = false;
      else if (a == "--start-pose") {
        const std::string v = value();
        start_pose.clear();
        for (size_t b = 0, e; b <= v.size(); b = e + 1) {
          e = std::min(v.find(',', b), v.size());
          start_pose.push_back(std::stod(v.substr(b, e - b)));
        }
        if (start_pose.size() != 3)
          throw std::invalid_argument("--start-pose must be x,y,yaw_deg, not " + v);
      }
      else if (a == "--linear-update") linear_update = std::stod(value());
      else if (a == "--angular-update") angular_update = std::stod(value());
      else if (a == "--temporal-update") temporal_update = std::stod(value());
      else if (a == "--no-wheel") msp.use_wheel = false;
      else if (a == "--mixture-gate") sp.mixture_needs_better_fit = true;
      else if (a == "--no-fuse") msp.fuse = false;
      else if (a == "--max-keypoints") fp.max_keypoints = std::stoi(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (bag.empty() == folder.empty() || out_traj.empty())
      throw std::invalid_argument("one of --bag and --folder, and --out-traj are required");
    if (sp.particles < 1) throw std::invalid_argument("--particles must be >= 1");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "slam_offline: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    if (!folder.empty()) bag = folder;
    const sigma::StereoInput reader(bag, sigma::BagStereoTopics(), rate > 0 ? rate : vp.frame_rate);
    // Rectified or raw camera (features/ros/stereo_info_geometry.h), as the nodelets do.
    const sigma::StereoInfoGeometry geo = sigma::stereoGeometryFromInfo(
        reader.leftInfo(), reader.rightInfo(), sigma::RectifiedMode::kAuto, reader.where());
    if (!geo.rectified)
      std::fprintf(stderr, "slam_offline: raw camera (%s): matching unrectified images\n",
                   geo.why_raw.c_str());
    const sigma::StereoCamera cam = geo.camera;
    const std::vector<sigma::StampedPose> gt = reader.groundTruthCamera();
    if (reader.unpairedImages() > 0)
      std::fprintf(stderr, "slam_offline: %s: %zu left images had no right image with the same "
                   "stamp (skipped)\n", bag.c_str(), reader.unpairedImages());
    size_t n = reader.size();
    if (max_frames > 0) n = std::min(n, static_cast<size_t>(max_frames) * every);
    if (n == 0)
      throw std::runtime_error(bag + ": no synchronized stereo pairs (left/right images with "
                               "equal stamps)");
    sp.base_to_cam = reader.baseToCamera();
    const sigma::SiftStereoMatcher matcher(fp);
    sigma::VoFrontEnd vo(cam, vp, msp);
    vo.visualOdometry().setRectification(geo.R1);  // motion in the raw left optical frame
    sigma::FilterFrontEndParams ffp;
    ffp.source.use_wheel = msp.use_wheel;
    ffp.source.wheel = msp.wheel;
    ffp.update_min_d = linear_update;   // as the nodelet's ~linearUpdate / ~angularUpdate /
    ffp.update_min_a = angular_update;  // ~temporalUpdate (0 / 0: every frame updates)
    ffp.update_period = std::max(0.0, temporal_update);
    sigma::FilterFrontEnd front(ffp);

    const sigma::BagStereoPair first = reader.pair(0);
    Eigen::Isometry3d T0 = (first.has_odom ? first.odom_base : Eigen::Isometry3d::Identity()) *
                           sp.base_to_cam;
    if (!start_pose.empty()) {
      Eigen::Isometry3d base = Eigen::Isometry3d::Identity();
      base.translation() << start_pose[0], start_pose[1], 0.0;
      base.linear() = Eigen::AngleAxisd(start_pose[2] * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T0 = base * sp.base_to_cam;
    } else if (anchor) {
      if (const sigma::StampedPose* g = sigma::poseAt(gt, first.stamp)) T0 = g->pose;
    }
    sigma::slam::SigmaSlam slam(sp, T0);
    sigma::StageTimes stages;  // per-stage wall time, printed as "stages_ms" (per frame)
    slam.setStageTimes(&stages);
    vo.visualOdometry().setStageTimes(&stages);
    std::unique_ptr<sigma::slam::DenseMapper> dense;
    if (!out_map.empty()) {
      dense.reset(new sigma::slam::DenseMapper(cam, sp.base_to_cam));
      dense->setRectification(geo.R1);
    }

    FILE* log = nullptr;
    if (!log_path.empty()) {
      log = std::fopen(log_path.c_str(), "w");
      if (!log) throw std::runtime_error("cannot write --log file " + log_path);
      std::fprintf(log, "frame,stamp,features,matches,new,pruned,motion,old_share,phi,"
                        "inlier_pred,inlier_best,inlier_global,n_eff,resampled\n");
    }
    std::vector<double> ms;
    std::vector<sigma::StampedPose> gt_traj;
    std::map<double, sigma::BagStereoPair> pending;  // images of the frames in `front`
    std::map<double, double> pending_ms;
    double front_ms = 0, slam_ms = 0;
    int mixture = 0, vo_failed = 0, empty_frames = 0, gated = 0;
    auto runSteps = [&](std::vector<sigma::FilterStep> steps) {
      for (sigma::FilterStep& st : steps) {
        const double stamp = st.frame.stamp;
        const sigma::BagStereoPair& p = pending.at(stamp);
        if (!st.update) {  // gated: the front end carries the motion into the next update
          ++gated;
          ms.push_back(pending_ms[stamp]);
          pending.erase(stamp);
          pending_ms.erase(stamp);
          continue;
        }
        const auto t1 = std::chrono::steady_clock::now();
        const sigma::slam::StepReport r = slam.process(st.frame, st.motion, false, st.odom_base);
        if (dense) {
          sigma::StageTimer grid_timer(&stages, "grid");
          cv::Mat left_rect, right_rect;
          sigma::rectifiedImages(geo, p.left, p.right, &left_rect, &right_rect);
          dense->addFrame(stamp, left_rect, right_rect, slam.bestPose());
        }
        const double s_ms = sigma::msSince(t1);
        slam_ms += s_ms;
        ms.push_back(pending_ms[stamp] + s_ms);
        mixture += r.mixture_used;
        if (log)
          std::fprintf(log, "%d,%.3f,%d,%d,%d,%d,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.1f,%d\n", r.frame,
                       stamp, r.features, r.matches, r.new_landmarks, r.pruned,
                       r.motion_source.c_str(), r.old_share, r.phi, r.inlier_share,
                       r.best_inlier_share, r.global_inlier_share, r.n_eff, r.resampled ? 1 : 0);
        if (const sigma::StampedPose* g = sigma::poseAt(gt, stamp)) gt_traj.push_back(*g);
        pending.erase(stamp);
        pending_ms.erase(stamp);
      }
    };
    for (size_t i = 0; i < n; i += every) {
      const sigma::BagStereoPair pair = i == 0 ? first : reader.pair(i);
      const auto t0 = std::chrono::steady_clock::now();
      sigma::StereoMatchStats mst;
      sigma::StereoFrame frame = sigma::matchStereoPair(matcher, geo, pair.left, pair.right, &mst);
      stages.add("extract", mst.extract_ms);
      stages.add("stereo_match", mst.match_ms);
      frame.stamp = pair.stamp;
      const Eigen::Isometry3d* odom = pair.has_odom ? &pair.odom_base : nullptr;
      const sigma::VoFrameResult v = vo.process(frame, odom, sp.base_to_cam);
      const double f_ms = sigma::msSince(t0);
      if (i > 0 && !v.vo.ok()) ++vo_failed;
      if (frame.features.empty()) ++empty_frames;
      front_ms += f_ms;
      pending[pair.stamp] = pair;
      pending_ms[pair.stamp] = f_ms;
      if (v.sample.published) front.addVo(sigma::asPublished(v.sample));  // as a subscriber sees it
      front.addFrame(frame, odom, sp.base_to_cam);
      runSteps(front.poll(pair.stamp));
      sigma::progressBar("slam_offline", std::min(i + every, n), n,
                        std::to_string(slam.liveLandmarks()) + " landmarks, " +
                            std::to_string(mixture) + " mixture");
    }
    runSteps(front.poll(-1));
    if (log) std::fclose(log);
    const std::vector<sigma::StampedPose> traj = slam.bestTrajectory();
    sigma::writeTum(out_traj, traj);
    if (!gt_out.empty()) {
      if (gt_traj.empty())
        std::fprintf(stderr, "slam_offline: %s has no ground truth; %s not written\n", bag.c_str(),
                     gt_out.c_str());
      else
        sigma::writeTum(gt_out, gt_traj);
    }
    const std::vector<sigma::Landmark> lms = slam.bestMap();
    if (dense) {
      const sigma::slam::OccupancyGrid grid = dense->buildGrid(traj);
      sigma::slam::saveMapDirectory(out_map, lms, grid, traj, [&](const std::string& p) {
        dense->writeOctomap(traj, p);
      });
      std::fprintf(stderr, "slam_offline: map written to %s (%zu landmarks, %dx%d grid)\n",
                   out_map.c_str(), lms.size(), grid.width(), grid.height());
    }
    const sigma::EndDrift drift = sigma::endDrift(traj, gt);
    std::string extra;
    if (drift.matched > 1) {
      char buf[160];
      std::snprintf(buf, sizeof buf, ",\"distance_m\":%.3f,\"end_error_m\":%.4f,"
                    "\"end_drift_percent\":%.3f", drift.distance, drift.end_error, drift.percent());
      extra = buf;
    }
    std::vector<double> sorted = ms;
    std::sort(sorted.begin(), sorted.end());
    double mean = 0;
    for (double v : ms) mean += v;
    mean /= ms.size();
    const double p95 = sorted[std::min(sorted.size() - 1, static_cast<size_t>(0.95 * sorted.size()))];
    std::string sources;
    for (const auto& [k, c] : front.sources())
      if (k != "first") sources += (sources.empty() ? "\"" : ",\"") + k + "\":" + std::to_string(c);
    rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    std::printf("{\"frames\":%zu,\"ms_per_frame_mean\":%.2f,\"ms_per_frame_p95\":%.2f,"
                "\"landmarks\":%zu,\"peak_rss_mb\":%.1f,\"particles\":%d,\"proposal\":\"%s\","
                "\"front_end_ms_mean\":%.2f,\"slam_ms_mean\":%.2f,\"mixture_frames\":%d,"
                "\"vo_failed\":%d,\"empty_frames\":%d,\"updates\":%d,\"sources\":{%s},\"dropped\":%d%s,"
                "\"stages_ms\":{%s}}\n",
                ms.size(), mean, p95, lms.size(), ru.ru_maxrss / 1024.0, sp.particles,
                sp.mixture ? "mixture" : "standard", front_ms / ms.size(), slam_ms / ms.size(),
                mixture, vo_failed, empty_frames, static_cast<int>(ms.size()) - gated,
                sources.c_str(), front.droppedFrames(),
                extra.c_str(), stages.json("", static_cast<double>(ms.size())).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nslam_offline: %s\n", e.what());
    return 1;
  }
  return 0;
}
