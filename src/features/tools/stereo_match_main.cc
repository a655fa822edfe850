// stereo_match: runs the SIFT stereo matcher on one image pair.
//
//   rosrun sigma_robot stereo_match LEFT RIGHT [--calib stereo.yaml] [--json out.json]
//          [--max-keypoints N] [--ratio R] [--row-tolerance PX] [--max-disparity PX]
//          [--uniqueness R]   (SiftStereoParams::uniqueness_ratio; 0 = off)
//
// Without --calib the pair is taken as rectified and only pixels and disparities are output.
// With a raw calibration (K1 D1 K2 D2 R T, see features/stereo_calibration.h) the pair is
// matched unrectified (epipolar-line distance) and output in rectified pixels; with a
// rectified one (fx fy cx cy baseline) it is matched row by row. Prints one JSON line
//   {"left_keypoints":..,"right_keypoints":..,"matches":..,"ms":..}
// and --json writes every match (ul, vl, ur, vr, disparity, and x, y, z when calibrated).
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

#include "common/cli_args.h"
#include "common/timing.h"
#include "common/atomic_file.h"
#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: stereo_match LEFT RIGHT [--calib stereo.yaml] [--json out.json]\n"
               "       [--max-keypoints N] [--ratio R] [--row-tolerance PX] "
               "[--max-disparity PX] [--uniqueness R]\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string left_path, right_path, calib_path, json_path;
  sigma::SiftStereoParams params;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--calib") calib_path = value();
      else if (a == "--json") json_path = value();
      else if (a == "--max-keypoints") {
        params.max_keypoints = std::stoi(value());
        params.keypoint_reference_area = 0;  // given: exactly this many per image
      }
      else if (a == "--ratio") params.ratio = std::stod(value());
      else if (a == "--row-tolerance") params.row_tolerance = std::stod(value());
      else if (a == "--max-disparity") params.max_disparity = std::stod(value());
      else if (a == "--uniqueness") params.uniqueness_ratio = std::stod(value());
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else args.positional({&left_path, &right_path});
    }
    if (right_path.empty()) throw std::invalid_argument("need LEFT and RIGHT images");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereo_match: %s\n", e.what());
    usage();
    return 2;
  }
  try {
    const cv::Mat left = cv::imread(left_path, cv::IMREAD_GRAYSCALE);
    if (left.empty()) throw std::runtime_error(left_path + ": cannot read image");
    const cv::Mat right = cv::imread(right_path, cv::IMREAD_GRAYSCALE);
    if (right.empty()) throw std::runtime_error(right_path + ": cannot read image");
    if (left.size() != right.size())
      throw std::runtime_error(left_path + " and " + right_path + " differ in size");
    const sigma::SiftStereoMatcher matcher(params);
    const bool calibrated = !calib_path.empty();
    sigma::StereoFrame frame;
    const auto t0 = std::chrono::steady_clock::now();
    if (calibrated) {
      const sigma::StereoCalibration calib = sigma::loadStereoCalibration(calib_path);
      if (calib.size != left.size())
        throw std::runtime_error(calib_path + ": calibration is for " +
                                 std::to_string(calib.size.width) + "x" +
                                 std::to_string(calib.size.height) + " images, " + left_path +
                                 " is " + std::to_string(left.cols) + "x" +
                                 std::to_string(left.rows));
      if (calib.rectified) {
        frame = matcher.match(left, right, calib.rectified_camera);
      } else {
        const sigma::StereoRectification rect(calib);
        frame = matcher.matchUnrectified(left, right, rect);
      }
    } else {
      // Pixels and disparities only: any camera with a positive focal length and baseline.
      frame = matcher.match(left, right,
                            sigma::StereoCamera::fromFov(left.cols, left.rows, 1.0, 1.0));
    }
    const double ms = sigma::msSince(t0);
    char head[256];
    std::snprintf(head, sizeof head,
                  "\"left_keypoints\":%d,\"right_keypoints\":%d,\"matches\":%zu,\"ms\":%.2f",
                  frame.left_keypoints, frame.right_keypoints, frame.features.size(), ms);
    std::printf("{%s}\n", head);
    if (!json_path.empty()) {
      sigma::AtomicFile out(json_path);
      auto& s = out.stream();
      s << "{" << head << ",\"calibrated\":" << (calibrated ? "true" : "false")
        << ",\"features\":[";
      char buf[256];
      for (size_t i = 0; i < frame.features.size(); ++i) {
        const sigma::StereoFeature& f = frame.features[i];
        std::snprintf(buf, sizeof buf,
                      "%s\n{\"ul\":%.3f,\"vl\":%.3f,\"ur\":%.3f,\"vr\":%.3f,\"disparity\":%.3f",
                      i ? "," : "", f.u_left, f.v_left, f.u_right, f.v_right,
                      f.u_left - f.u_right);
        s << buf;
        if (calibrated) {
          std::snprintf(buf, sizeof buf, ",\"x\":%.5f,\"y\":%.5f,\"z\":%.5f", f.P.x(), f.P.y(),
                        f.P.z());
          s << buf;
        }
        s << "}";
      }
      s << "]}\n";
      out.commit();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereo_match: %s\n", e.what());
    return 1;
  }
  return 0;
}
