// mcl_build_truth_map: a landmark map (maps/<name>/landmarks.bin, common/landmark.h) from a
// simulator mapping bag and its ground truth, for testing sigma-MCL independently of sigma-SLAM.
// Each frame's SIFT stereo features are placed in `world` with the true camera pose; a feature
// whose key matches (Lowe ratio) a landmark seen in the last --window frames and whose position
// agrees (Mahalanobis d^2 < --gate) is fused into it (information-form Kalman update, the
// thesis' per-landmark filter, §5.2); otherwise it starts a new landmark. Landmarks observed
// fewer than --min-observations times are dropped at the end.
//
//   rosrun sigma_robot mcl_build_truth_map --bag BAG --out DIR [--every N] [--max-frames N]
//       [--window 30] [--gate 16] [--min-observations 2] [--max-depth 8]
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/descriptor_index.h"
#include "common/landmark.h"
#include "common/ros/bag_stereo_reader.h"
#include "features/ros/stereo_info_geometry.h"
#include "features/sift_stereo_matcher.h"
#include "common/cli_args.h"
#include "common/offline_tools.h"

namespace {
const char* kUsage =
    "usage: mcl_build_truth_map --bag BAG --out DIR [--every N] [--max-frames N] [--window 30]\n"
    "       [--gate 16] [--min-observations 2] [--max-depth 8]\n";
}

int main(int argc, char** argv) {
  using namespace sigma;
  std::string bag, out;
  int every = 1, max_frames = 0, window = 30, min_obs = 2;
  double gate = 16, max_depth = 8;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--bag") bag = value();
      else if (a == "--out") out = value();
      else if (a == "--every") every = std::max(1, std::stoi(value()));
      else if (a == "--max-frames") max_frames = std::stoi(value());
      else if (a == "--window") window = std::stoi(value());
      else if (a == "--gate") gate = std::stod(value());
      else if (a == "--min-observations") min_obs = std::stoi(value());
      else if (a == "--max-depth") max_depth = std::stod(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (bag.empty() || out.empty()) throw std::invalid_argument("--bag and --out are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcl_build_truth_map: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    BagStereoReader reader(bag);
    // Rectified or raw camera (features/ros/stereo_info_geometry.h), as the nodelets do.
    const StereoInfoGeometry geo = stereoGeometryFromInfo(
        reader.leftInfo(), reader.rightInfo(), RectifiedMode::kAuto,
        "bag " + bag + ", topics /stereo/left/camera_info and /stereo/right/camera_info");
    const auto gt = reader.groundTruthCamera();
    if (gt.empty())
      throw std::runtime_error(bag + " has no ground truth (/ground_truth/odom): a truth map "
                               "needs the simulator's camera poses");
    const SiftStereoMatcher matcher;
    std::vector<Landmark> lms;
    std::vector<int> last_frame;
    size_t n = reader.size();
    if (max_frames > 0) n = std::min(n, static_cast<size_t>(max_frames) * every);
    int frame_no = 0, fused = 0, skipped = 0;
    for (size_t i = 0; i < n; i += every, ++frame_no) {
      const BagStereoPair pair = reader.pair(i);
      const StampedPose* g = poseAt(gt, pair.stamp);
      if (!g) {
        ++skipped;
        continue;
      }
      const StereoFrame f = matchStereoPair(matcher, geo, pair.left, pair.right);
      const Eigen::Matrix3d R = g->pose.linear();
      // Landmarks seen recently: the candidates for re-observation.
      std::vector<int> recent;
      std::vector<Descriptor> recent_desc;
      for (size_t k = 0; k < lms.size(); ++k)
        if (frame_no - last_frame[k] <= window) {
          recent.push_back(static_cast<int>(k));
          recent_desc.push_back(lms[k].descriptor);
        }
      DescriptorIndexParams ip;
      ip.brute_force_below = 1 << 30;  // exact search (the recent set is small)
      DescriptorIndex index(ip);
      index.build(recent_desc);
      std::vector<Descriptor> queries;
      std::vector<int> qfeat;
      for (size_t j = 0; j < f.features.size(); ++j)
        if (f.features[j].P.z() > 0 && f.features[j].P.z() <= max_depth) {
          queries.push_back(f.features[j].descriptor);
          qfeat.push_back(static_cast<int>(j));
        }
      std::vector<int> match_of(queries.size(), -1);
      if (!recent.empty())
        for (const auto& m : index.match(queries, 0.8f)) match_of[m.query] = recent[m.train];
      std::vector<char> touched(lms.size(), 0);
      for (size_t q = 0; q < queries.size(); ++q) {
        const StereoFeature& sf = f.features[qfeat[q]];
        const Eigen::Vector3d P = g->pose * sf.P;
        const Eigen::Matrix3d C = R * sf.C * R.transpose();
        const int k = match_of[q];
        if (k >= 0 && !touched[k]) {
          Landmark& l = lms[k];
          const Eigen::Vector3d e = P - l.P;
          if (e.dot((C + l.C).inverse() * e) < gate) {
            const Eigen::Matrix3d Il = l.C.inverse(), Io = C.inverse();
            const Eigen::Matrix3d Cn = (Il + Io).inverse();
            l.P = Cn * (Il * l.P + Io * P);
            l.C = 0.5 * (Cn + Cn.transpose());
            ++l.observations;
            l.last_seen = pair.stamp;
            last_frame[k] = frame_no;
            touched[k] = 1;
            ++fused;
            continue;
          }
        }
        Landmark l;
        l.P = P;
        l.C = 0.5 * (C + C.transpose());
        l.scale = sf.scale;
        l.orientation = sf.orientation;
        l.descriptor = sf.descriptor;
        l.observations = 1;
        l.last_seen = pair.stamp;
        lms.push_back(l);
        last_frame.push_back(frame_no);
        touched.push_back(1);
      }
      progressBar("mcl_build_truth_map", std::min(i + every, n), n,
                       std::to_string(lms.size()) + " landmarks");
    }
    std::vector<Landmark> kept;
    for (const auto& l : lms)
      if (static_cast<int>(l.observations) >= min_obs) kept.push_back(l);
    if (kept.empty()) throw std::runtime_error(bag + ": no landmark was observed " + std::to_string(min_obs) + " times");
    std::filesystem::create_directories(out);
    writeLandmarks((std::filesystem::path(out) / "landmarks.bin").string(), kept);
    std::printf("{\"frames\":%d,\"landmarks\":%zu,\"candidates\":%zu,\"fused_observations\":%d,"
                "\"frames_without_ground_truth\":%d}\n",
                frame_no, kept.size(), lms.size(), fused, skipped);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nmcl_build_truth_map: %s\n", e.what());
    return 1;
  }
  return 0;
}
