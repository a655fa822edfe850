#include "perception/face_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace sigma {
namespace perception {

void FaceDetectorParams::validate() const {
  auto bad = [](const std::string& m) { throw std::runtime_error("face detector: " + m); };
  skin.validate("face detector skin model");
  if (majority_window < 1 || majority_window % 2 == 0) bad("majority_window must be odd >= 1");
  if (min_area < 1) bad("min_area must be >= 1");
  if (!(face_width > 0) || !(face_height > 0)) bad("face_width and face_height must be > 0");
  if (!(area_sigma > 0) || !(depth_sigma > 0) || !(height_sigma > 0))
    bad("area_sigma, depth_sigma and height_sigma must be > 0");
  if (!(area_ratio > 0)) bad("area_ratio must be > 0");
  if (!(min_depth >= 0) || !(max_depth > min_depth)) bad("need 0 <= min_depth < max_depth");
  if (!(depth_trim >= 0 && depth_trim < 0.5)) bad("depth_trim must be in [0, 0.5)");
  if (!(split_area_ratio >= 0)) bad("split_area_ratio must be >= 0 (0 = off)");
  if (!(head_rows_ratio > 0)) bad("head_rows_ratio must be > 0");
}

cv::Mat skinProbability(const cv::Mat& bgr, const SkinModel& m) {
  if (bgr.type() != CV_8UC3)
    throw std::runtime_error("skinProbability: image must be 8-bit 3-channel BGR");
  cv::Mat p(bgr.size(), CV_32FC1);
  // The V factor is a table over the 256 values of max(R, G, B); H and S are computed.
  float lut_v[256];
  for (int i = 0; i < 256; ++i) lut_v[i] = static_cast<float>(peakGaussian(i / 255.0, m.v_mean, m.v_sigma));
  const double inv_hs = 1.0 / m.h_sigma;
  const float inv_ss = static_cast<float>(1.0 / m.s_sigma);
  for (int y = 0; y < bgr.rows; ++y) {
    const uchar* s = bgr.ptr<uchar>(y);
    float* o = p.ptr<float>(y);
    for (int x = 0; x < bgr.cols; ++x, s += 3) {
      const int b = s[0], g = s[1], r = s[2];
      const int mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
      const float pv = lut_v[mx];
      if (mx == mn || pv < 1e-6f) {  // grey (hue undefined, S = 0) or V far off: not skin
        o[x] = 0.f;
        continue;
      }
      const float d = static_cast<float>(mx - mn);
      const float sat = d / mx;
      float h;
      if (mx == r)
        h = (g - b) / d;
      else if (mx == g)
        h = 2.f + (b - r) / d;
      else
        h = 4.f + (r - g) / d;
      h *= 60.f;
      if (h < 0) h += 360.f;
      float dh = std::abs(h - static_cast<float>(m.h_mean));
      if (dh > 180.f) dh = 360.f - dh;
      const float zh = dh * static_cast<float>(inv_hs);
      const float zs = (sat - static_cast<float>(m.s_mean)) * inv_ss;
      const float z2 = zh * zh + zs * zs;
      o[x] = z2 > 36.f ? 0.f : pv * std::exp(-0.5f * z2);  // beyond 6 sigma: < 1.6e-8
    }
  }
  return p;
}

cv::Mat majorityFilter(const cv::Mat& mask, int k) {
  if (mask.type() != CV_8UC1) throw std::runtime_error("majorityFilter: mask must be CV_8UC1");
  if (k < 1 || k % 2 == 0) throw std::runtime_error("majorityFilter: window must be odd");
  cv::Mat bin = mask != 0;  // 0 / 255
  if (k == 1) return bin;
  cv::Mat ones;
  bin.convertTo(ones, CV_8U, 1.0 / 255);
  cv::Mat count;
  cv::boxFilter(ones, count, CV_16U, cv::Size(k, k), cv::Point(-1, -1), false,
                cv::BORDER_CONSTANT);
  return count > (k * k) / 2;
}

std::vector<FaceCandidate> components(const cv::Mat& mask, const cv::Mat& depth, int min_area,
                                      double min_depth, double max_depth, double trim) {
  if (mask.type() != CV_8UC1) throw std::runtime_error("components: mask must be CV_8UC1");
  const bool has_depth = !depth.empty();
  if (has_depth && (depth.type() != CV_32FC1 || depth.size() != mask.size()))
    throw std::runtime_error("components: depth must be CV_32FC1 of the mask's size");
  if (!(trim >= 0 && trim < 0.5)) throw std::runtime_error("components: trim must be in [0, 0.5)");
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 4, CV_32S);
  std::vector<std::vector<float>> z(n);
  if (has_depth) {
    for (int y = 0; y < mask.rows; ++y) {
      const int* l = labels.ptr<int>(y);
      const float* d = depth.ptr<float>(y);
      for (int x = 0; x < mask.cols; ++x) {
        if (l[x] == 0 || stats.at<int>(l[x], cv::CC_STAT_AREA) < min_area) continue;
        const float v = d[x];
        if (std::isfinite(v) && v >= min_depth && v <= max_depth) z[l[x]].push_back(v);
      }
    }
  }
  std::vector<FaceCandidate> out;
  for (int i = 1; i < n; ++i) {
    const int area = stats.at<int>(i, cv::CC_STAT_AREA);
    if (area < min_area) continue;
    FaceCandidate c;
    c.box = cv::Rect(stats.at<int>(i, cv::CC_STAT_LEFT), stats.at<int>(i, cv::CC_STAT_TOP),
                     stats.at<int>(i, cv::CC_STAT_WIDTH), stats.at<int>(i, cv::CC_STAT_HEIGHT));
    c.u = centroids.at<double>(i, 0);
    c.v = centroids.at<double>(i, 1);
    c.area = area;
    std::vector<float>& zi = z[i];
    c.depth_pixels = static_cast<int>(zi.size());
    if (!zi.empty()) {
      // Mean of the depths between the trim and 1 - trim quantiles (trim 0: the plain mean).
      size_t lo = 0, hi = zi.size();
      if (trim > 0) {
        std::sort(zi.begin(), zi.end());
        lo = static_cast<size_t>(trim * zi.size());
        hi = std::max(lo + 1, zi.size() - lo);
      }
      double sum = 0;
      for (size_t k = lo; k < hi; ++k) sum += zi[k];
      c.depth = sum / (hi - lo);
    }
    out.push_back(c);
  }
  return out;
}

void scoreCandidate(const FaceDetectorParams& p, const Intrinsics& K, FaceCandidate* c,
                    const Eigen::Isometry3d* T_floor_cam) {
  c->p_height = 1;
  c->height = 0;
  if (!(c->depth > 0)) {
    c->model_area = c->p_area = c->p_depth = c->score = 0;
    return;
  }
  const double D = c->depth;
  c->model_area = K.fx * K.fy * p.face_width * p.face_height / (D * D);
  c->p_area = peakGaussian(c->area, p.area_ratio * c->model_area, p.area_sigma * c->model_area);
  c->p_depth = peakGaussian(D, p.depth_mean, p.depth_sigma);
  c->position = Eigen::Vector3d((c->u - K.cx) * D / K.fx, (c->v - K.cy) * D / K.fy, D);
  if (T_floor_cam) {
    c->height = (*T_floor_cam * c->position).z();
    c->p_height = peakGaussian(c->height, p.height_mean, p.height_sigma);
  }
  c->score = c->p_area * c->p_depth * c->p_height;
}

bool headOfBlob(const FaceDetectorParams& p, const Intrinsics& K, const cv::Mat& mask,
                const cv::Mat& depth, const FaceCandidate& blob, FaceCandidate* head) {
  if (!(p.split_area_ratio > 0) || !(blob.depth > 0) || !(blob.model_area > 0)) return false;
  const int rows = static_cast<int>(std::lround(p.head_rows_ratio * K.fy * p.face_height / blob.depth));
  if (blob.area <= p.split_area_ratio * blob.model_area || blob.box.height <= rows) return false;
  const cv::Rect top(blob.box.x, blob.box.y, blob.box.width, rows);
  std::vector<FaceCandidate> parts =
      components(mask(top), depth(top), p.min_area, p.min_depth, p.max_depth, p.depth_trim);
  if (parts.empty()) return false;
  *head = *std::max_element(parts.begin(), parts.end(), [](const FaceCandidate& a,
                                                          const FaceCandidate& b) {
    return a.area < b.area;
  });
  // Two faces side by side (or a face and a neighbour's arm) merged in these rows are no face.
  if (head->box.width > 2 * K.fx * p.face_width / blob.depth) return false;
  head->box.x += top.x;
  head->box.y += top.y;
  head->u += top.x;
  head->v += top.y;
  return true;
}

FaceDetector::FaceDetector(const FaceDetectorParams& p) { setParams(p); }

void FaceDetector::setParams(const FaceDetectorParams& p) {
  p.validate();
  p_ = p;
}

std::vector<FaceCandidate> FaceDetector::detect(const cv::Mat& bgr, const cv::Mat& depth,
                                                const Intrinsics& K, FaceDetectorDebug* debug,
                                                const Eigen::Isometry3d* T_floor_cam) const {
  if (bgr.type() != CV_8UC3)
    throw std::runtime_error("face detector: the image must be 8-bit BGR (3 channels)");
  if (depth.empty() || depth.type() != CV_32FC1 || depth.size() != bgr.size())
    throw std::runtime_error("face detector: depth must be CV_32FC1 metres of the image's size");
  if (!(K.fx > 0) || !(K.fy > 0))
    throw std::runtime_error("face detector: focal lengths must be > 0");
  cv::Mat prob = skinProbability(bgr, p_.skin);
  cv::Mat mask = prob > p_.skin_threshold;
  cv::Mat filtered = majorityFilter(mask, p_.majority_window);
  std::vector<FaceCandidate> cands =
      components(filtered, depth, p_.min_area, p_.min_depth, p_.max_depth, p_.depth_trim);
  for (FaceCandidate& c : cands) scoreCandidate(p_, K, &c, T_floor_cam);
  const size_t blobs = cands.size();
  for (size_t i = 0; i < blobs; ++i) {
    FaceCandidate head;
    if (!headOfBlob(p_, K, filtered, depth, cands[i], &head)) continue;
    scoreCandidate(p_, K, &head, T_floor_cam);
    cands.push_back(head);
  }
  std::sort(cands.begin(), cands.end(),
            [](const FaceCandidate& a, const FaceCandidate& b) { return a.score > b.score; });
  std::vector<FaceCandidate> faces;
  for (const FaceCandidate& c : cands)
    if (c.score > p_.min_score) faces.push_back(c);
  if (debug) {
    debug->probability = prob;
    debug->mask = mask;
    debug->filtered = filtered;
    debug->candidates = cands;
  }
  return faces;
}

cv::Mat drawFaces(const cv::Mat& bgr, const FaceDetectorDebug& debug,
                  const std::vector<FaceCandidate>& faces) {
  cv::Mat out = bgr.clone();
  if (!debug.filtered.empty()) out.setTo(cv::Scalar(255, 0, 255), debug.filtered);
  for (const FaceCandidate& c : debug.candidates)
    cv::rectangle(out, c.box, cv::Scalar(160, 160, 160), 1);
  for (const FaceCandidate& c : faces) {
    cv::rectangle(out, c.box, cv::Scalar(0, 255, 0), 2);
    char txt[32];
    std::snprintf(txt, sizeof txt, "%.2f %.1fm", c.score, c.depth);
    cv::putText(out, txt, c.box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(0, 255, 0), 1);
  }
  return out;
}

}  // namespace perception
}  // namespace sigma
