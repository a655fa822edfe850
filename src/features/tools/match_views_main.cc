// match_views: SIFT matching between two views that are not a rectified stereo pair
// (features/view_matcher.h): ratio + mutual test, per-match affine refinement, optional
// homography check; optionally scored against a ground-truth homography.
//
//   rosrun sigma_robot match_views IMAGE1 IMAGE2 [--homography] [--no-refine] [--seed S]
//          [--max-keypoints N] [--ratio R] [--ransac-threshold PX] [--inlier-threshold PX]
//          [--truth H.xml] [--json out.json]
//
// Prints one JSON line
//   {"keypoints1":..,"keypoints2":..,"ratio_mutual":..,"refined":..,"matches":..,"ms":..}
// plus "homography":[9 values] with --homography, and with --truth (an OpenCV FileStorage
// file whose first node is the 3x3 image1 -> image2 homography, e.g. opencv-doc's H1to3p.xml)
// "within_3px" (share of kept matches within 3 px of it) and "median_error_px".
// --json writes every kept match (x1, y1, x2, y2, distance, zncc).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/atomic_file.h"
#include "common/cli_args.h"
#include "common/timing.h"
#include "features/sift_stereo_matcher.h"
#include "features/view_matcher.h"

namespace {

void usage() {
  std::fprintf(stderr,
               "usage: match_views IMAGE1 IMAGE2 [--homography] [--no-refine] [--seed S]\n"
               "       [--max-keypoints N] [--ratio R] [--ransac-threshold PX] "
               "[--inlier-threshold PX]\n       [--truth H.xml] [--json out.json]\n");
}

cv::Matx33d loadHomography(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception&) {
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot read (OpenCV FileStorage)");
  cv::Mat H;
  try {
    fs.getFirstTopLevelNode() >> H;
  } catch (const cv::Exception&) {
    H.release();  // not a matrix node: reported below
  }
  if (H.rows != 3 || H.cols != 3 || H.channels() != 1)
    throw std::runtime_error(path + ": first node is not a 3x3 matrix");
  H.convertTo(H, CV_64F);
  return cv::Matx33d(H.ptr<double>());
}

}  // namespace

int main(int argc, char** argv) {
  std::string path1, path2, truth_path, json_path;
  sigma::SiftStereoParams sift;
  sift.max_keypoints = 2000;
  sift.keypoint_reference_area = 0;  // an exact per-image budget, whatever the image size
  sigma::ViewMatchParams params;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      if (a == "--homography") params.homography = true;
      else if (a == "--no-refine") params.refine = false;
      else if (a == "--seed") params.seed = std::stoull(args.value());
      else if (a == "--max-keypoints") sift.max_keypoints = std::stoi(args.value());
      else if (a == "--ratio") params.ratio = std::stod(args.value());
      else if (a == "--ransac-threshold") params.ransac_threshold = std::stod(args.value());
      else if (a == "--inlier-threshold") params.inlier_threshold = std::stod(args.value());
      else if (a == "--truth") truth_path = args.value();
      else if (a == "--json") json_path = args.value();
      else if (a == "-h" || a == "--help") { usage(); return 0; }
      else args.positional({&path1, &path2});
    }
    if (path2.empty()) throw std::invalid_argument("need IMAGE1 and IMAGE2");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "match_views: %s\n", e.what());
    usage();
    return 2;
  }
  try {
    const cv::Mat im1 = cv::imread(path1, cv::IMREAD_GRAYSCALE);
    if (im1.empty()) throw std::runtime_error(path1 + ": cannot read image");
    const cv::Mat im2 = cv::imread(path2, cv::IMREAD_GRAYSCALE);
    if (im2.empty()) throw std::runtime_error(path2 + ": cannot read image");
    cv::Matx33d truth;
    if (!truth_path.empty()) truth = loadHomography(truth_path);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<cv::KeyPoint> k1, k2;
    cv::Mat d1, d2;
    const sigma::SiftStereoMatcher extractor(sift);
    extractor.extractPair(im1, im2, &k1, &d1, &k2, &d2);
    const sigma::ViewMatchResult res = sigma::matchViews(im1, im2, k1, d1, k2, d2, params);
    const double ms = sigma::msSince(t0);
    std::string head = "\"keypoints1\":" + std::to_string(k1.size()) +
                       ",\"keypoints2\":" + std::to_string(k2.size()) +
                       ",\"ratio_mutual\":" + std::to_string(res.ratio_mutual) +
                       ",\"refined\":" + std::to_string(res.refined) +
                       ",\"matches\":" + std::to_string(res.matches.size());
    char buf[512];
    std::snprintf(buf, sizeof buf, ",\"ms\":%.1f", ms);
    head += buf;
    if (params.homography) {
      head += ",\"ransac_inliers\":" + std::to_string(res.ransac_inliers) + ",\"homography\":";
      if (!res.homography_found) {
        head += "null";
      } else {
        const cv::Matx33d& H = res.homography;
        std::snprintf(buf, sizeof buf, "[%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g]", H(0, 0),
                      H(0, 1), H(0, 2), H(1, 0), H(1, 1), H(1, 2), H(2, 0), H(2, 1), H(2, 2));
        head += buf;
      }
    }
    if (!truth_path.empty()) {
      std::vector<double> err;
      for (const auto& m : res.matches) err.push_back(sigma::transferError(truth, m.p1, m.p2));
      const double within = err.empty() ? 0.0
          : 1.0 * std::count_if(err.begin(), err.end(), [](double e) { return e <= 3.0; }) /
                err.size();
      std::nth_element(err.begin(), err.begin() + err.size() / 2, err.end());
      std::snprintf(buf, sizeof buf, ",\"within_3px\":%.4f,\"median_error_px\":%.3f", within,
                    err.empty() ? 0.0 : err[err.size() / 2]);
      head += buf;
    }
    std::printf("{%s}\n", head.c_str());
    if (!json_path.empty()) {
      sigma::AtomicFile out(json_path);
      auto& s = out.stream();
      s << "{" << head << ",\"correspondences\":[";
      for (size_t i = 0; i < res.matches.size(); ++i) {
        const sigma::ViewMatch& m = res.matches[i];
        std::snprintf(buf, sizeof buf,
                      "%s\n{\"x1\":%.3f,\"y1\":%.3f,\"x2\":%.3f,\"y2\":%.3f,\"distance\":%.1f,"
                      "\"zncc\":%.4f}",
                      i ? "," : "", m.p1.x, m.p1.y, m.p2.x, m.p2.y, m.distance, m.zncc);
        s << buf;
      }
      s << "]}\n";
      out.commit();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "match_views: %s\n", e.what());
    return 1;
  }
  return 0;
}
