// vo_offline: SIFT stereo matching + visual odometry over a bag at full CPU speed.
//
//   rosrun sigma_robot vo_offline (--bag BAG | --folder DIR) --out vo.tum [--params YAML]...
//       [--rate HZ] [--gt-out gt.tum] [--every N]
//       [--max-frames N] [--max-keypoints N] [--seed N] [--no-anchor] [--essential-init 0|1]
//       [--left-topic T] [--right-topic T] [--left-info T] [--right-info T]
//       [--rectified auto|true|false] [--no-wheel] [--no-fuse] [--max-gap-frames N]
//
// The same front end as the visual_odometry nodelet (odometry/vo_front_end.h): with wheel
// odometry in the bag (/odom) VO failures are bridged by the wheels and the two are fused
// (--no-wheel: VO alone, as a robot without wheel odometry; --no-fuse: wheels only when VO
// fails); after a gap VO re-matches the last good keyframe.
//
// Raw (distorted, unrectified) cameras work as in the nodelets (features/ros/
// stereo_info_geometry.h): --rectified auto (default) decides from the camera_info pair; raw
// pairs are matched unrectified with the camera_info's K, D, R, P, VO runs on P's rectified
// camera and its motion is expressed in the raw left optical frame (the camera_info's frame).
//
// --folder reads an image folder directly (KITTI layout with calib.txt and optional poses.txt:
// features/ros/stereo_input.h); --rate is its frame rate without times.txt (default: the
// visual_odometry frame_rate parameter). --params applies the sift_stereo and visual_odometry
// sections of a parameter file (params/*.yaml, the nodelets' parameter names), in order; the
// flags after it override it.
//
// Writes a TUM trajectory of the left camera optical frame (one row for the first frame and
// for every frame with a motion from any source; frames with no motion at all are left out).
// With ground truth in the bag (simulator) the trajectory starts at the ground-truth pose of
// the first frame (--no-anchor: at the identity); --gt-out writes the ground-truth camera
// poses of the same frames. A progress bar goes to stderr; one JSON summary line to stdout:
//   {"frames":..,"ok":..,"failed":..,"features_ms":..,"vo_ms":..,"statuses":{..},
//    "sources":{"visual":..,"fused":..,"wheel":..,"none":..},"wheel":true|false,
//    "width":..,"height":..,"keypoint_budget":..,"distance_m":..,"end_error_m":..,
//    "end_drift_percent":..}   (the last three with ground truth)
// ("ok"/"failed"/"statuses": visual odometry alone; "sources": what the trajectory used.)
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
#include "features/sift_stereo_matcher.h"
#include "odometry/vo_front_end.h"

namespace {

const char* kUsage =
    "usage: vo_offline (--bag BAG | --folder DIR) --out vo.tum [--params YAML]... [--rate HZ]\n"
    "       [--gt-out gt.tum] [--every N] [--max-frames N]\n"
    "       [--max-keypoints N] [--seed N] [--no-anchor] [--essential-init 0|1]\n"
    "       [--left-topic T] [--right-topic T] [--left-info T] [--right-info T]\n"
    "       [--rectified auto|true|false] [--no-wheel] [--no-fuse] [--max-gap-frames N]\n";

}  // namespace

int main(int argc, char** argv) {
  std::string bag, folder, out, gt_out;
  double rate = 0;
  int every = 1, max_frames = 0;
  bool anchor = true;
  sigma::BagStereoTopics topics;
  sigma::SiftStereoParams fp;
  sigma::VisualOdometryParams vp;
  sigma::MotionSourceParams msp;
  sigma::RectifiedMode mode = sigma::RectifiedMode::kAuto;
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
        sigma::applyParamFile(value(), {&ft, &vt});
      }
      else if (a == "--out") out = value();
      else if (a == "--gt-out") gt_out = value();
      else if (a == "--every") every = std::max(1, std::stoi(value()));
      else if (a == "--max-frames") max_frames = std::stoi(value());
      else if (a == "--max-keypoints") fp.max_keypoints = std::stoi(value());
      else if (a == "--seed") vp.essential.seed = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--no-anchor") anchor = false;
      else if (a == "--essential-init") vp.essential_init = std::stoi(value()) != 0;
      else if (a == "--left-topic") topics.left_image = value();
      else if (a == "--right-topic") topics.right_image = value();
      else if (a == "--left-info") topics.left_info = value();
      else if (a == "--right-info") topics.right_info = value();
      else if (a == "--rectified") mode = sigma::parseRectifiedMode(value());
      else if (a == "--no-wheel") msp.use_wheel = false;
      else if (a == "--no-fuse") msp.fuse = false;
      else if (a == "--max-gap-frames") vp.max_gap_frames = std::stoi(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (bag.empty() == folder.empty() || out.empty())
      throw std::invalid_argument("one of --bag and --folder, and --out are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vo_offline: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    if (!folder.empty()) bag = folder;
    const sigma::StereoInput reader(bag, topics, rate > 0 ? rate : vp.frame_rate);
    const sigma::StereoInfoGeometry geo = sigma::stereoGeometryFromInfo(
        reader.leftInfo(), reader.rightInfo(), mode, reader.where());
    if (!geo.rectified)
      std::fprintf(stderr, "vo_offline: raw camera (%s): matching unrectified images\n",
                   geo.why_raw.c_str());
    const sigma::StereoCamera cam = geo.camera;
    const std::vector<sigma::StampedPose> gt = reader.groundTruthCamera();
    const sigma::SiftStereoMatcher matcher(fp);
    sigma::VoFrontEnd front(cam, vp, msp);
    front.visualOdometry().setRectification(geo.R1);  // motion in the raw left optical frame
    const Eigen::Isometry3d base_cam = reader.baseToCamera();
    size_t n = reader.size();
    if (max_frames > 0) n = std::min(n, static_cast<size_t>(max_frames) * every);
    if (n == 0) throw std::runtime_error(bag + ": no synchronized stereo pairs on " +
                                         topics.left_image + " / " + topics.right_image);
    std::vector<sigma::StampedPose> traj, gt_traj;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    std::map<std::string, int> statuses;
    double features_ms = 0, vo_ms = 0;
    sigma::StageTimes stages;  // per-stage wall time, printed as "stages_ms" (per frame)
    front.visualOdometry().setStageTimes(&stages);
    int frames = 0, ok = 0;
    for (size_t i = 0; i < n; i += every) {
      const sigma::BagStereoPair pair = reader.pair(i);
      auto t0 = std::chrono::steady_clock::now();
      sigma::StereoMatchStats mst;
      sigma::StereoFrame frame = sigma::matchStereoPair(matcher, geo, pair.left, pair.right, &mst);
      frame.stamp = pair.stamp;
      features_ms += sigma::msSince(t0);
      stages.add("extract", mst.extract_ms);
      stages.add("stereo_match", mst.match_ms);
      t0 = std::chrono::steady_clock::now();
      const sigma::VoFrameResult r = front.process(frame, pair.has_odom ? &pair.odom_base : nullptr,
                                                   base_cam);
      const sigma::MotionEstimate& m = r.vo;
      vo_ms += sigma::msSince(t0);
      ++frames;
      ++statuses[sigma::statusName(m.status)];
      const sigma::StampedPose* g = sigma::poseAt(gt, pair.stamp);
      if (r.sample.first && traj.empty()) {
        if (anchor && g) origin = g->pose;
      }
      ok += m.ok();
      if (r.sample.published) {
        traj.push_back({pair.stamp, origin * r.sample.pose});
        if (g) gt_traj.push_back(*g);
      }
      if (!m.ok() && m.status != sigma::MotionEstimate::Status::kNoPrevious) {
        std::fprintf(stderr, "\nvo_offline: frame %zu (t=%.3f): %s: %s -> %s\n", i, pair.stamp,
                     sigma::statusName(m.status), m.message.c_str(), r.motion.motion.source.c_str());
      } else if (!r.motion.note.empty() && r.motion.source != sigma::MotionSourceKind::kFirst) {
        std::fprintf(stderr, "\nvo_offline: frame %zu (t=%.3f): %s\n", i, pair.stamp,
                     r.motion.note.c_str());
      }
      sigma::progressBar("vo_offline", std::min(i + every, n), n, std::to_string(ok) + " ok");
    }
    sigma::writeTum(out, traj);
    if (!gt_out.empty()) {
      if (gt_traj.empty())
        std::fprintf(stderr, "vo_offline: %s has no ground truth; %s not written\n", bag.c_str(),
                     gt_out.c_str());
      else
        sigma::writeTum(gt_out, gt_traj);
    }
    const sigma::EndDrift drift = sigma::endDrift(traj, gt);
    std::string extra = ",\"width\":" + std::to_string(cam.width) + ",\"height\":" +
                        std::to_string(cam.height) + ",\"keypoint_budget\":" +
                        std::to_string(matcher.keypointBudget(cam.width, cam.height));
    if (drift.matched > 1) {
      char buf[160];
      std::snprintf(buf, sizeof buf, ",\"distance_m\":%.3f,\"end_error_m\":%.4f,"
                    "\"end_drift_percent\":%.3f", drift.distance, drift.end_error, drift.percent());
      extra += buf;
    }
    std::string st;
    for (const auto& [k, v] : statuses) st += (st.empty() ? "\"" : ",\"") + k + "\":" + std::to_string(v);
    std::string so;
    for (const auto& [k, v] : front.motionSource().counts())
      if (k != "first") so += (so.empty() ? "\"" : ",\"") + k + "\":" + std::to_string(v);
    std::printf("{\"frames\":%d,\"ok\":%d,\"failed\":%d,\"features_ms\":%.2f,\"vo_ms\":%.2f,"
                "\"statuses\":{%s},\"sources\":{%s},\"wheel\":%s%s,\"stages_ms\":{%s}}\n", frames, ok,
                frames - 1 - ok, features_ms / frames, vo_ms / frames, st.c_str(), so.c_str(),
                front.motionSource().wheelSeen() ? "true" : "false", extra.c_str(),
                stages.json("", frames).c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nvo_offline: %s\n", e.what());
    return 1;
  }
  return 0;
}
