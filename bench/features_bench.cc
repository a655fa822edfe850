// features_bench: SIFT extraction + stereo matching time per frame, one JSON line per case.
//
//   features_bench [--frames N] [--data DIR]
//
// Input: the rectified Middlebury "aloe" pair shipped by Debian's opencv-doc (aloeL/aloeR.jpg),
// resized to 320x240 and 640x480; keypoint budgets 600 (default) and unlimited; each with the
// default disparity uniqueness check and without it (uniqueness_ratio 0, the baseline of the
// same run: "match_ms_vs_no_check" is the ratio of the two match times).
// ms_per_frame is wall time (both images are processed concurrently); cpu_ms_per_frame is the
// process CPU time, which does not depend on what else runs on the machine.
#include <algorithm>
#include <chrono>
#include <ctime>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "features/sift_stereo_matcher.h"

int main(int argc, char** argv) {
  int frames = 20;
  std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--frames") frames = std::max(1, std::stoi(argv[i + 1]));
    else if (a == "--data") data = std::string(argv[i + 1]) + "/";
  }
  const cv::Mat L = cv::imread(data + "aloeL.jpg", cv::IMREAD_GRAYSCALE);
  const cv::Mat R = cv::imread(data + "aloeR.jpg", cv::IMREAD_GRAYSCALE);
  if (L.empty() || R.empty()) {
    std::fprintf(stderr, "features_bench: cannot read %saloeL.jpg / aloeR.jpg (opencv-doc)\n",
                 data.c_str());
    return 1;
  }
  for (const cv::Size size : {cv::Size(320, 240), cv::Size(640, 480)}) {
    for (const int budget : {600, 0}) {
     double no_check_match_ms = 0;
     for (const double uniqueness : {0.0, sigma::SiftStereoParams().uniqueness_ratio}) {
      cv::Mat l, r;
      cv::resize(L, l, size, 0, 0, cv::INTER_AREA);
      cv::resize(R, r, size, 0, 0, cv::INTER_AREA);
      sigma::SiftStereoParams p;
      p.max_keypoints = budget;
      p.keypoint_reference_area = 0;  // the budget itself, per image
      p.max_disparity = size.width * 0.3;
      p.uniqueness_ratio = uniqueness;
      const sigma::SiftStereoMatcher matcher(p);
      const auto cam = sigma::StereoCamera::fromFov(size.width, size.height, 1.0, 0.12);
      matcher.match(l, r, cam);  // warm-up
      std::vector<double> total, extract, match;
      size_t matches = 0;
      int kl = 0;
      const std::clock_t c0 = std::clock();
      for (int f = 0; f < frames; ++f) {
        sigma::StereoMatchStats st;
        const auto t0 = std::chrono::steady_clock::now();
        const sigma::StereoFrame fr = matcher.match(l, r, cam, &st);
        total.push_back(std::chrono::duration<double, std::milli>(
                            std::chrono::steady_clock::now() - t0).count());
        extract.push_back(st.extract_ms);
        match.push_back(st.match_ms);
        matches = fr.features.size();
        kl = fr.left_keypoints;
      }
      const double cpu_ms = 1000.0 * (std::clock() - c0) / CLOCKS_PER_SEC / frames;
      auto mean = [](const std::vector<double>& v) {
        double s = 0;
        for (double x : v) s += x;
        return s / v.size();
      };
      std::sort(total.begin(), total.end());
      if (uniqueness == 0) no_check_match_ms = mean(match);
      std::printf("{\"bench\":\"features_sift_stereo\",\"width\":%d,\"height\":%d,"
                  "\"max_keypoints\":%d,\"uniqueness_ratio\":%.2f,\"frames\":%d,"
                  "\"left_keypoints\":%d,\"matches\":%zu,\"extract_ms\":%.2f,"
                  "\"match_ms\":%.2f,\"match_ms_vs_no_check\":%.2f,\"ms_per_frame\":%.2f,"
                  "\"median_ms\":%.2f,\"cpu_ms_per_frame\":%.2f}\n",
                  size.width, size.height, budget, uniqueness, frames, kl, matches,
                  mean(extract), mean(match), mean(match) / no_check_match_ms, mean(total),
                  total[total.size() / 2], cpu_ms);
      std::fflush(stdout);
     }
    }
  }
  return 0;
}
