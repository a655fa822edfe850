#include "features/match_refinement.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

namespace sigma {
namespace {

cv::Mat toGreyFloat(const cv::Mat& img, const char* name) {
  if (img.empty()) throw std::invalid_argument(std::string("refineMatchesAffine: ") + name +
                                               " is empty");
  cv::Mat grey, f;
  if (img.channels() == 3) cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  else if (img.channels() == 1) grey = img;
  else throw std::invalid_argument(std::string("refineMatchesAffine: ") + name +
                                   " must have 1 or 3 channels");
  grey.convertTo(f, CV_32F);
  return f;
}

}  // namespace

std::vector<RefinedMatch> refineMatchesAffine(const cv::Mat& image1, const cv::Mat& image2,
                                              const std::vector<cv::KeyPoint>& kp1,
                                              const std::vector<cv::KeyPoint>& kp2,
                                              const std::vector<cv::DMatch>& matches,
                                              const AffineRefineParams& params,
                                              RefineStats* stats) {
  const cv::Mat f1 = toGreyFloat(image1, "image1"), f2 = toGreyFloat(image2, "image2");
  if (params.half_window < 2) throw std::invalid_argument("refineMatchesAffine: half_window < 2");
  RefineStats st;
  st.input = static_cast<int>(matches.size());
  std::vector<RefinedMatch> out;
  const int w = params.half_window, side = 2 * w + 1;
  const cv::TermCriteria term(cv::TermCriteria::COUNT | cv::TermCriteria::EPS,
                              params.max_iterations, params.epsilon);
  for (size_t i = 0; i < matches.size(); ++i) {
    const cv::DMatch& m = matches[i];
    if (m.queryIdx < 0 || m.queryIdx >= static_cast<int>(kp1.size()) || m.trainIdx < 0 ||
        m.trainIdx >= static_cast<int>(kp2.size()))
      throw std::invalid_argument("refineMatchesAffine: match " + std::to_string(i) +
                                  " has a keypoint index out of range");
    const cv::KeyPoint& a = kp1[m.queryIdx];
    const cv::KeyPoint& b = kp2[m.trainIdx];
    const int x0 = static_cast<int>(std::lround(a.pt.x)) - w;
    const int y0 = static_cast<int>(std::lround(a.pt.y)) - w;
    if (x0 < 0 || y0 < 0 || x0 + side > f1.cols || y0 + side > f1.rows) {
      ++st.border;
      continue;
    }
    const cv::Mat templ = f1(cv::Rect(x0, y0, side, side));
    // Predicted local map: scale ratio and orientation difference of the two keypoints
    // (OpenCV angles are in degrees, same sense in both images).
    const double s = a.size > 0 ? b.size / a.size : 1.0;
    const double th = (b.angle - a.angle) * CV_PI / 180.0;
    const double c = s * std::cos(th), sn = s * std::sin(th);
    // W maps template pixel u to image 2: A (u + x0 - a) + b.
    cv::Mat W = (cv::Mat_<float>(2, 3) << c, -sn, 0, sn, c, 0);
    const double ux = x0 - a.pt.x, uy = y0 - a.pt.y;
    W.at<float>(0, 2) = static_cast<float>(c * ux - sn * uy + b.pt.x);
    W.at<float>(1, 2) = static_cast<float>(sn * ux + c * uy + b.pt.y);
    double rho = 0;
    try {
      rho = cv::findTransformECC(templ, f2, W, cv::MOTION_AFFINE, term, cv::noArray(),
                                 params.gauss_filter);
    } catch (const cv::Exception&) {
      ++st.not_converged;
      continue;
    }
    if (!std::isfinite(rho) || rho < params.min_zncc) {
      ++st.low_zncc;
      continue;
    }
    const cv::Matx23f Wm(W);
    const float tx = a.pt.x - x0, ty = a.pt.y - y0;  // keypoint 1 in template coordinates
    const cv::Point2f q(Wm(0, 0) * tx + Wm(0, 1) * ty + Wm(0, 2),
                        Wm(1, 0) * tx + Wm(1, 1) * ty + Wm(1, 2));
    if (cv::norm(q - b.pt) > params.max_shift) {
      ++st.too_far;
      continue;
    }
    RefinedMatch r;
    r.index = static_cast<int>(i);
    r.p1 = a.pt;
    r.p2 = q;
    r.zncc = rho;
    // Image-1 pixel x -> template x - (x0, y0) -> image 2.
    r.affine = Wm;
    r.affine(0, 2) -= Wm(0, 0) * x0 + Wm(0, 1) * y0;
    r.affine(1, 2) -= Wm(1, 0) * x0 + Wm(1, 1) * y0;
    out.push_back(r);
  }
  if (stats) *stats = st;
  return out;
}

}  // namespace sigma
