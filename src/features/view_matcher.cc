#include "features/view_matcher.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>

namespace sigma {

std::vector<cv::DMatch> matchDescriptors(const cv::Mat& d1, const cv::Mat& d2, double ratio,
                                         bool mutual) {
  std::vector<cv::DMatch> out;
  if (d1.empty() || d2.rows < 2) return out;
  if (d1.cols != d2.cols || d1.type() != CV_32F || d2.type() != CV_32F)
    throw std::invalid_argument("matchDescriptors: descriptors must be CV_32F of equal width");
  cv::BFMatcher bf(cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  bf.knnMatch(d1, d2, knn, 2);
  std::vector<cv::DMatch> back;
  if (mutual) bf.match(d2, d1, back);
  for (const auto& m : knn) {
    if (m.size() < 2 || m[0].distance >= ratio * m[1].distance) continue;
    if (mutual && back[m[0].trainIdx].trainIdx != m[0].queryIdx) continue;
    out.push_back(m[0]);
  }
  return out;
}

double transferError(const cv::Matx33d& H, const cv::Point2f& a, const cv::Point2f& b) {
  const cv::Vec3d t = H * cv::Vec3d(a.x, a.y, 1.0);
  if (std::abs(t[2]) < 1e-12) return INFINITY;
  return std::hypot(t[0] / t[2] - b.x, t[1] / t[2] - b.y);
}

bool fitHomography(const std::vector<cv::Point2f>& p1, const std::vector<cv::Point2f>& p2,
                   const ViewMatchParams& params, cv::Matx33d* homography,
                   std::vector<uint8_t>* inliers, int* ransac_inliers) {
  if (p1.size() != p2.size())
    throw std::invalid_argument("fitHomography: " + std::to_string(p1.size()) + " vs " +
                                std::to_string(p2.size()) + " points");
  inliers->assign(p1.size(), 0);
  if (ransac_inliers) *ransac_inliers = 0;
  if (p1.size() < 4) return false;
  cv::UsacParams usac;
  usac.threshold = params.ransac_threshold;
  usac.confidence = params.confidence;
  usac.maxIterations = params.ransac_iterations;
  usac.randomGeneratorState = static_cast<int>(params.seed & 0x7fffffff);
  usac.score = cv::SCORE_METHOD_MSAC;
  usac.sampler = cv::SAMPLING_UNIFORM;
  usac.loMethod = cv::LOCAL_OPTIM_INNER_LO;
  usac.isParallel = false;  // deterministic for the seed
  cv::Mat mask;
  cv::Mat H = cv::findHomography(p1, p2, mask, usac);
  if (H.empty()) return false;
  std::vector<cv::Point2f> in1, in2;
  for (size_t i = 0; i < p1.size(); ++i)
    if (mask.at<uchar>(static_cast<int>(i))) {
      in1.push_back(p1[i]);
      in2.push_back(p2[i]);
    }
  if (ransac_inliers) *ransac_inliers = static_cast<int>(in1.size());
  if (in1.size() < 4) return false;
  const cv::Mat refit = cv::findHomography(in1, in2, 0);  // least squares + LM on the inliers
  if (!refit.empty()) H = refit;
  cv::Mat H64;
  H.convertTo(H64, CV_64F);
  const cv::Matx33d Hd(H64.ptr<double>());
  *homography = Hd * (1.0 / Hd(2, 2));
  for (size_t i = 0; i < p1.size(); ++i)
    (*inliers)[i] = transferError(*homography, p1[i], p2[i]) <= params.inlier_threshold;
  return true;
}

ViewMatchResult matchViews(const cv::Mat& image1, const cv::Mat& image2,
                           const std::vector<cv::KeyPoint>& kp1, const cv::Mat& d1,
                           const std::vector<cv::KeyPoint>& kp2, const cv::Mat& d2,
                           const ViewMatchParams& params) {
  if (static_cast<int>(kp1.size()) != d1.rows || static_cast<int>(kp2.size()) != d2.rows)
    throw std::invalid_argument("matchViews: " + std::to_string(kp1.size()) + "/" +
                                std::to_string(kp2.size()) + " keypoints but " +
                                std::to_string(d1.rows) + "/" + std::to_string(d2.rows) +
                                " descriptors");
  ViewMatchResult result;
  const std::vector<cv::DMatch> raw = matchDescriptors(d1, d2, params.ratio, params.mutual);
  result.ratio_mutual = static_cast<int>(raw.size());
  std::vector<ViewMatch> matches;
  if (params.refine) {
    for (const RefinedMatch& r : refineMatchesAffine(image1, image2, kp1, kp2, raw,
                                                     params.refine_params,
                                                     &result.refine_stats)) {
      const cv::DMatch& m = raw[r.index];
      matches.push_back({m.queryIdx, m.trainIdx, r.p1, r.p2, m.distance, r.zncc});
    }
  } else {
    for (const cv::DMatch& m : raw)
      matches.push_back({m.queryIdx, m.trainIdx, kp1[m.queryIdx].pt, kp2[m.trainIdx].pt,
                         m.distance, 0.0});
  }
  result.refined = static_cast<int>(matches.size());
  if (params.homography) {
    std::vector<cv::Point2f> p1, p2;
    for (const ViewMatch& m : matches) {
      p1.push_back(m.p1);
      p2.push_back(m.p2);
    }
    std::vector<uint8_t> keep;
    result.homography_found =
        fitHomography(p1, p2, params, &result.homography, &keep, &result.ransac_inliers);
    std::vector<ViewMatch> kept;
    for (size_t i = 0; i < matches.size(); ++i)
      if (keep[i]) kept.push_back(matches[i]);
    matches.swap(kept);
  }
  result.matches = std::move(matches);
  return result;
}

}  // namespace sigma
