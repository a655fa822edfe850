// features_bench: SIFT extraction + stereo matching time per frame by stage, one JSON line per
// case, each with OpenCV's own cv::SIFT::detectAndCompute on the same left image measured in
// the same run (the floor for extraction: ratios, not absolute times, compare across runs).
//
//   features_bench [--frames N] [--data DIR] [--sizes 320x240,640x480,...] [--stages-only]
//
// Input: the rectified Middlebury "aloe" pair shipped by Debian's opencv-doc (aloeL/aloeR.jpg),
// resized to each size (default 320x240, 640x480, 1241x376 = KITTI's width and height).
// Lines:
//  "features_stages" (every size, default parameters: the keypoint budget scales with the
//    area): detect_ms / describe_ms = cv::SIFT detect() then compute() on the left image
//    (split only here; the matcher calls detectAndCompute), opencv_sift_ms = the floor,
//    extract_ms = the matcher's left + right extraction (concurrent), stereo_match_ms = row
//    search + ratio/mutual + uniqueness/subpixel checks, of which checks_ms; ratios
//    extract_vs_opencv_sift (pair vs one image: 1 = both images for the price of one) and
//    total_vs_opencv_sift; each size twice, `first_octave` -1 (default: cv::SIFT's doubled
//    image) and 0 (SIFT from the image's own resolution; the floor stays cv::SIFT's default).
//  "features_sift_stereo" (320x240 and 640x480, unless --stages-only): budgets 600 and
//    unlimited, with the disparity uniqueness check and without it (match_ms_vs_no_check).
// ms_per_frame is wall time; cpu_ms_per_frame the process CPU time (all threads).
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "bench_util.h"
#include "common/timing.h"
#include "features/sift_stereo_matcher.h"

using sigma::bench::cpuMs;

namespace {

using Clock = std::chrono::steady_clock;

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

struct CaseResult {
  double total = 0, median_total = 0, extract = 0, match = 0, checks = 0, cpu = 0;
  int left_keypoints = 0;
  size_t matches = 0;
};

CaseResult runMatcher(const sigma::SiftStereoMatcher& matcher, const cv::Mat& l, const cv::Mat& r,
                      const sigma::StereoCamera& cam, int frames) {
  matcher.match(l, r, cam);  // warm-up
  std::vector<double> total, extract, match, checks;
  CaseResult res;
  const double c0 = cpuMs();
  for (int f = 0; f < frames; ++f) {
    sigma::StereoMatchStats st;
    const auto t0 = Clock::now();
    const sigma::StereoFrame fr = matcher.match(l, r, cam, &st);
    total.push_back(sigma::msSince(t0));
    extract.push_back(st.extract_ms);
    match.push_back(st.match_ms);
    checks.push_back(st.checks_ms);
    res.matches = fr.features.size();
    res.left_keypoints = fr.left_keypoints;
  }
  res.cpu = (cpuMs() - c0) / frames;
  res.total = mean(total);
  res.median_total = median(total);
  res.extract = mean(extract);
  res.match = mean(match);
  res.checks = mean(checks);
  return res;
}

// OpenCV's SIFT alone on one image with the matcher's parameters: detectAndCompute (the
// floor), and detect() + compute() separately (where the extraction time goes).
struct OpenCvSift {
  double detect_and_compute = 0, detect = 0, describe = 0;
  int keypoints = 0;
};

OpenCvSift runOpenCvSift(const sigma::SiftStereoMatcher& matcher, const cv::Mat& img, int frames) {
  const sigma::SiftStereoParams& p = matcher.params();
  cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(matcher.keypointBudget(img.cols, img.rows), p.octave_layers,
                       p.contrast_threshold, p.edge_threshold, p.sift_sigma);
  std::vector<cv::KeyPoint> k;
  cv::Mat d;
  sift->detectAndCompute(img, cv::noArray(), k, d);  // warm-up
  std::vector<double> dc, det, des;
  OpenCvSift out;
  for (int f = 0; f < frames; ++f) {
    auto t0 = Clock::now();
    sift->detectAndCompute(img, cv::noArray(), k, d);
    dc.push_back(sigma::msSince(t0));
    out.keypoints = static_cast<int>(k.size());
    t0 = Clock::now();
    sift->detect(img, k);
    det.push_back(sigma::msSince(t0));
    t0 = Clock::now();
    sift->compute(img, k, d);
    des.push_back(sigma::msSince(t0));
  }
  out.detect_and_compute = median(dc);
  out.detect = median(det);
  out.describe = median(des);
  return out;
}

std::vector<cv::Size> parseSizes(const std::string& s) {
  std::vector<cv::Size> out;
  size_t pos = 0;
  while (pos < s.size()) {
    size_t e = s.find(',', pos);
    if (e == std::string::npos) e = s.size();
    int w = 0, h = 0;
    if (std::sscanf(s.substr(pos, e - pos).c_str(), "%dx%d", &w, &h) == 2 && w > 16 && h > 16)
      out.emplace_back(w, h);
    pos = e + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 20;
  bool stages_only = false;
  std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<cv::Size> sizes{{320, 240}, {640, 480}, {1241, 376}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has = i + 1 < argc;
    if (a == "--frames" && has) frames = std::max(1, std::stoi(argv[++i]));
    else if (a == "--data" && has) data = std::string(argv[++i]) + "/";
    else if (a == "--sizes" && has) sizes = parseSizes(argv[++i]);
    else if (a == "--stages-only") stages_only = true;
    else {
      std::fprintf(stderr, "features_bench: unknown argument %s\nusage: features_bench [--frames N] "
                   "[--data DIR] [--sizes WxH,...] [--stages-only]\n", a.c_str());
      return 2;
    }
  }
  const cv::Mat L = cv::imread(data + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat R = cv::imread(data + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  if (L.empty() || R.empty()) {
    std::fprintf(stderr, "features_bench: cannot read %saloeL.jpg / aloeR.jpg (opencv-doc)\n",
                 data.c_str());
    return 1;
  }
  for (const cv::Size size : sizes) {
    cv::Mat l, r;
    cv::resize(L, l, size, 0, 0, cv::INTER_AREA);
    cv::resize(R, r, size, 0, 0, cv::INTER_AREA);
    for (const int first_octave : {-1, 0}) {
    sigma::SiftStereoParams p;  // defaults: budget per 320x240, scaled with the area
    p.max_disparity = size.width * 0.3;
    p.first_octave = first_octave;  // -1 = the default; 0 = SIFT from the image's own size
    const sigma::SiftStereoMatcher matcher(p);
    const auto cam = sigma::StereoCamera::fromFov(size.width, size.height, 1.0, 0.12);
    const OpenCvSift cv_sift = runOpenCvSift(matcher, l, frames);
    const CaseResult c = runMatcher(matcher, l, r, cam, frames);
    std::printf("{\"bench\":\"features_stages\",\"width\":%d,\"height\":%d,\"first_octave\":%d,\"frames\":%d,"
                "\"keypoint_budget\":%d,\"left_keypoints\":%d,\"matches\":%zu,"
                "\"detect_ms\":%.2f,\"describe_ms\":%.2f,\"opencv_sift_ms\":%.2f,"
                "\"extract_ms\":%.2f,\"stereo_match_ms\":%.2f,\"checks_ms\":%.2f,"
                "\"ms_per_frame\":%.2f,\"median_ms\":%.2f,\"cpu_ms_per_frame\":%.2f,"
                "\"extract_vs_opencv_sift\":%.3f,\"total_vs_opencv_sift\":%.3f}\n",
                size.width, size.height, first_octave, frames,
                matcher.keypointBudget(size.width, size.height),
                c.left_keypoints, c.matches, cv_sift.detect, cv_sift.describe,
                cv_sift.detect_and_compute, c.extract, c.match, c.checks, c.total, c.median_total,
                c.cpu, c.extract / cv_sift.detect_and_compute,
                c.total / cv_sift.detect_and_compute);
    std::fflush(stdout);
    }
  }
  if (stages_only) return 0;
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    cv::Mat l, r;
    cv::resize(L, l, size, 0, 0, cv::INTER_AREA);
    cv::resize(R, r, size, 0, 0, cv::INTER_AREA);
    for (const int budget : {600, 0}) {
      double no_check_match_ms = 0;
      for (const double uniqueness : {0.0, sigma::SiftStereoParams().uniqueness_ratio}) {
        sigma::SiftStereoParams p;
        p.max_keypoints = budget;
        p.keypoint_reference_area = 0;  // the budget itself, per image
        p.max_disparity = size.width * 0.3;
        p.uniqueness_ratio = uniqueness;
        const sigma::SiftStereoMatcher matcher(p);
        const auto cam = sigma::StereoCamera::fromFov(size.width, size.height, 1.0, 0.12);
        const CaseResult c = runMatcher(matcher, l, r, cam, frames);
        if (uniqueness == 0) no_check_match_ms = c.match;
        std::printf("{\"bench\":\"features_sift_stereo\",\"width\":%d,\"height\":%d,"
                    "\"max_keypoints\":%d,\"uniqueness_ratio\":%.2f,\"frames\":%d,"
                    "\"left_keypoints\":%d,\"matches\":%zu,\"extract_ms\":%.2f,"
                    "\"match_ms\":%.2f,\"match_ms_vs_no_check\":%.2f,\"ms_per_frame\":%.2f,"
                    "\"median_ms\":%.2f,\"cpu_ms_per_frame\":%.2f}\n",
                    size.width, size.height, budget, uniqueness, frames, c.left_keypoints,
                    c.matches, c.extract, c.match, c.match / no_check_match_ms, c.total,
                    c.median_total, c.cpu);
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
