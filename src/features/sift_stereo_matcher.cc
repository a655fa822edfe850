#include "features/sift_stereo_matcher.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <future>
#include <stdexcept>

#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/timing.h"
#include "features/stereo_calibration.h"

namespace sigma {
namespace {

using Clock = std::chrono::steady_clock;

cv::Mat toGrey(const cv::Mat& image, const char* which) {
  if (image.empty()) throw std::invalid_argument(std::string(which) + " image is empty");
  cv::Mat grey;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  else if (image.channels() == 4) cv::cvtColor(image, grey, cv::COLOR_BGRA2GRAY);
  else grey = image;
  if (grey.depth() != CV_8U) grey.convertTo(grey, CV_8U);
  return grey;
}

float descriptorDistance(const float* a, const float* b) {
  float s = 0;
  for (int k = 0; k < 128; ++k) {
    const float d = a[k] - b[k];
    s += d * d;
  }
  return std::sqrt(s);
}

// A left/right pair passing the geometric constraints, with its descriptor distance.
struct Candidate {
  int left, right;
  float dist;
};

// Lowe ratio test (left side) + absolute cap + mutual best. Returns the accepted pairs.
std::vector<Candidate> selectMatches(const std::vector<Candidate>& cands, int n_left,
                                               int n_right, const SiftStereoParams& p,
                                               StereoMatchStats* st) {
  constexpr float kInf = 1e30f;
  std::vector<float> best_l(n_left, kInf), second_l(n_left, kInf), best_r(n_right, kInf);
  std::vector<int> arg_l(n_left, -1), arg_r(n_right, -1);
  for (const Candidate& c : cands) {
    if (c.dist < best_l[c.left]) {
      second_l[c.left] = best_l[c.left];
      best_l[c.left] = c.dist;
      arg_l[c.left] = c.right;
    } else if (c.dist < second_l[c.left]) {
      second_l[c.left] = c.dist;
    }
    if (c.dist < best_r[c.right] || (c.dist == best_r[c.right] && c.left < arg_r[c.right])) {
      best_r[c.right] = c.dist;
      arg_r[c.right] = c.left;
    }
  }
  std::vector<Candidate> out;
  for (int i = 0; i < n_left; ++i) {
    if (arg_l[i] < 0) continue;
    ++st->candidates;
    const bool ratio_ok = second_l[i] >= kInf || best_l[i] < p.ratio * second_l[i];
    const bool abs_ok = p.max_descriptor_distance <= 0 || best_l[i] <= p.max_descriptor_distance;
    if (!ratio_ok || !abs_ok) {
      ++st->ratio_rejected;
      continue;
    }
    if (p.mutual && arg_r[arg_l[i]] != i) {
      ++st->mutual_rejected;
      continue;
    }
    out.push_back({i, arg_l[i], best_l[i]});
  }
  return out;
}

// SIFT emits one keypoint per dominant orientation, so one image location can be matched
// several times; keep the closest descriptor pair per left location (one 3D point each).
std::vector<std::pair<int, int>> uniqueLocations(std::vector<Candidate> m,
                                                 const std::vector<cv::KeyPoint>& kl) {
  std::sort(m.begin(), m.end(), [&](const Candidate& a, const Candidate& b) {
    const cv::Point2f &pa = kl[a.left].pt, &pb = kl[b.left].pt;
    if (pa.y != pb.y) return pa.y < pb.y;
    if (pa.x != pb.x) return pa.x < pb.x;
    return a.dist < b.dist || (a.dist == b.dist && a.left < b.left);
  });
  std::vector<std::pair<int, int>> out;
  for (size_t k = 0; k < m.size(); ++k) {
    if (k > 0 && kl[m[k].left].pt == kl[m[k - 1].left].pt) continue;
    out.emplace_back(m[k].left, m[k].right);
  }
  return out;
}

bool scaleCompatible(const cv::KeyPoint& a, const cv::KeyPoint& b, double max_ratio) {
  if (max_ratio <= 0) return true;
  const double r = a.size > b.size ? a.size / b.size : b.size / a.size;
  return r <= max_ratio;
}

// Zero-mean normalised cross-correlation of (2w+1)^2 patches centred at integer pixels.
double zncc(const cv::Mat& L, const cv::Mat& R, int ul, int vl, int ur, int vr, int w) {
  double sl = 0, sr = 0, sll = 0, srr = 0, slr = 0;
  const int n = (2 * w + 1) * (2 * w + 1);
  for (int dy = -w; dy <= w; ++dy) {
    const uint8_t* pl = L.ptr<uint8_t>(vl + dy) + ul;
    const uint8_t* pr = R.ptr<uint8_t>(vr + dy) + ur;
    for (int dx = -w; dx <= w; ++dx) {
      const double a = pl[dx], b = pr[dx];
      sl += a;
      sr += b;
      sll += a * a;
      srr += b * b;
      slr += a * b;
    }
  }
  const double vl2 = sll - sl * sl / n, vr2 = srr - sr * sr / n;
  if (vl2 <= 1e-6 * n || vr2 <= 1e-6 * n) return -1;
  return (slr - sl * sr / n) / std::sqrt(vl2 * vr2);
}

// Refines the disparity of left pixel (ul, vl) around d0 along the same row of R. Returns
// false (keeping d0) when the patch leaves the image, the correlation is weak, or the peak is
// at the border of the search range.
bool refineDisparity(const cv::Mat& L, const cv::Mat& R, double ul, double vl, double d0,
                     const SiftStereoParams& p, double* d) {
  const int w = p.subpixel_half_window;
  const int ui = static_cast<int>(std::lround(ul)), vi = static_cast<int>(std::lround(vl));
  const int k0 = static_cast<int>(std::lround(d0));
  constexpr int kSearch = 2;
  if (vi - w < 0 || vi + w >= L.rows || ui - w < 0 || ui + w >= L.cols) return false;
  if (ui - (k0 + kSearch) - w < 0 || ui - (k0 - kSearch) + w >= R.cols) return false;
  double s[2 * kSearch + 1];
  int best = 0;
  for (int k = -kSearch; k <= kSearch; ++k) {
    s[k + kSearch] = zncc(L, R, ui, vi, ui - (k0 + k), vi, w);
    if (s[k + kSearch] > s[best]) best = k + kSearch;
  }
  if (best == 0 || best == 2 * kSearch || s[best] < p.subpixel_min_zncc) return false;
  const double a = s[best - 1], b = s[best], c = s[best + 1];
  const double den = a - 2 * b + c;
  if (den >= 0) return false;
  const double off = 0.5 * (a - c) / den;
  const double refined = k0 + (best - kSearch) + off;
  if (std::abs(refined - d0) > 1.0) return false;
  *d = refined;
  return true;
}

// True when the left patch at rectified (ul, vl) correlates along the right row, somewhere more
// than 2 px from disparity d (over [min_disparity, max_disparity]), at least
// p.uniqueness_ratio times as well as within 2 px of d: the match is one of several equally
// good positions (repetitive texture) or not the best one. Patches leaving the image are
// skipped; a match whose own patch leaves the image is kept (nothing to compare).
bool ambiguousDisparity(const cv::Mat& L, const cv::Mat& R, double ul, double vl, double d,
                        const SiftStereoParams& p) {
  const int w = p.uniqueness_half_window;
  const int ui = static_cast<int>(std::lround(ul)), vi = static_cast<int>(std::lround(vl));
  if (vi - w < 0 || vi + w >= L.rows || ui - w < 0 || ui + w >= L.cols) return false;
  const int k_lo = std::max(static_cast<int>(std::ceil(p.min_disparity)), ui + w - (R.cols - 1));
  const int k_hi = std::min(static_cast<int>(std::floor(p.max_disparity)), ui - w);
  const int kd = static_cast<int>(std::lround(d));
  if (k_hi < k_lo || kd < k_lo || kd > k_hi) return false;
  // ZNCC profile: the left patch is made zero-mean once, so each disparity needs only
  // sum(a' b), sum(b) and sum(b^2) over the right patch (integer pixels, exact sums).
  const int side = 2 * w + 1, n = side * side;
  std::vector<float> a(n);
  double mean = 0;
  for (int dy = -w, i = 0; dy <= w; ++dy)
    for (int dx = -w; dx <= w; ++dx, ++i) mean += a[i] = L.ptr<uint8_t>(vi + dy)[ui + dx];
  mean /= n;
  double saa = 0;
  for (float& x : a) {
    x -= static_cast<float>(mean);
    saa += x * x;
  }
  if (saa <= 1e-6 * n) return false;  // flat left patch: nothing to compare
  // Right columns x0 .. x0 + m + 2w - 1 cover every disparity: disparity k's patch starts at
  // column offset j = k_hi - k. Per offset, sum(a' b) accumulates in the same order as a
  // patch-by-patch loop (rows, then columns: bit-identical floats), but the loop over the
  // offsets is innermost (contiguous, vectorised); sum(b), sum(b^2) from column sums (exact).
  const int m = k_hi - k_lo + 1, cols = m + 2 * w, x0 = ui - k_hi - w;
  thread_local std::vector<float> strip, sab;
  thread_local std::vector<int> col_s, col_q;
  strip.resize(static_cast<size_t>(cols));
  sab.assign(static_cast<size_t>(m), 0.f);
  col_s.assign(static_cast<size_t>(cols), 0);
  col_q.assign(static_cast<size_t>(cols), 0);
  for (int dy = -w, i = 0; dy <= w; ++dy) {
    const uint8_t* pr = R.ptr<uint8_t>(vi + dy) + x0;
    for (int x = 0; x < cols; ++x) {
      const int b = pr[x];
      strip[x] = static_cast<float>(b);
      col_s[x] += b;
      col_q[x] += b * b;
    }
    for (int t = 0; t < side; ++t, ++i) {
      const float av = a[i];
      const float* bx = strip.data() + t;
      float* out = sab.data();
      for (int j = 0; j < m; ++j) out[j] += av * bx[j];
    }
  }
  std::vector<double> s(m);
  for (int k = k_lo; k <= k_hi; ++k) {
    const int j = k_hi - k;
    int sb = 0, sbb = 0;
    for (int t = 0; t < side; ++t) {
      sb += col_s[j + t];
      sbb += col_q[j + t];
    }
    const double vb = sbb - static_cast<double>(sb) * sb / n;
    s[k - k_lo] = vb <= 1e-6 * n ? -1.0 : sab[j] / std::sqrt(saa * vb);
  }
  double own = -1, other = -1;
  for (int k = k_lo; k <= k_hi; ++k) {
    const double v = s[k - k_lo];
    if (std::abs(k - kd) <= 2) {
      own = std::max(own, v);
    } else if ((k == k_lo || v >= s[k - 1 - k_lo]) && (k == k_hi || v >= s[k + 1 - k_lo])) {
      other = std::max(other, v);  // a local maximum away from the match
    }
  }
  return own <= 0 || other >= p.uniqueness_ratio * own;
}

void sortFeatures(std::vector<StereoFeature>* f) {
  std::sort(f->begin(), f->end(), [](const StereoFeature& a, const StereoFeature& b) {
    if (a.v_left != b.v_left) return a.v_left < b.v_left;
    if (a.u_left != b.u_left) return a.u_left < b.u_left;
    return a.u_right < b.u_right;
  });
}

}  // namespace

int SiftStereoMatcher::keypointBudget(int width, int height) const {
  const int base = std::max(0, params_.max_keypoints);
  const double area = static_cast<double>(width) * height;
  if (base == 0 || params_.keypoint_reference_area <= 0 || area <= params_.keypoint_reference_area)
    return base;
  return static_cast<int>(std::lround(base * area / params_.keypoint_reference_area));
}

void SiftStereoMatcher::extract(const cv::Mat& image, std::vector<cv::KeyPoint>* keypoints,
                                cv::Mat* descriptors) const {
  const cv::Mat grey = toGrey(image, "SIFT input");
  cv::Ptr<cv::SIFT> sift =
      cv::SIFT::create(keypointBudget(grey.cols, grey.rows), params_.octave_layers,
                       params_.contrast_threshold, params_.edge_threshold, params_.sift_sigma);
  keypoints->clear();
  if (params_.first_octave == 0) {
    // cv::SIFT always doubles its input: give it the image halved (2x2 means), so its octave
    // -1 is this image's octave 0. Half pixel i is centred on x = 2i + 0.5; cv::SIFT reports
    // half/doubled coordinates 0.25 px right of the truth (its bilinear doubling puts doubled
    // pixel j at j/2 - 0.25, and it halves j): x = 2 (x' - 0.25) + 0.5 = 2 x'. (The default
    // pyramid's keypoints keep that +0.25 px, in u and v of both images alike.)
    cv::Mat half;
    cv::resize(grey, half, cv::Size(grey.cols / 2, grey.rows / 2), 0, 0, cv::INTER_AREA);
    sift->detectAndCompute(half, cv::noArray(), *keypoints, *descriptors);
    for (cv::KeyPoint& k : *keypoints) {
      k.pt = cv::Point2f(2.f * k.pt.x, 2.f * k.pt.y);
      k.size *= 2.f;
      k.octave += 1;  // the octave byte: one octave coarser in this image's pyramid
    }
  } else if (params_.first_octave == -1) {
    sift->detectAndCompute(grey, cv::noArray(), *keypoints, *descriptors);
  } else {
    throw std::invalid_argument("sift_stereo: first_octave must be -1 or 0, got " +
                                std::to_string(params_.first_octave));
  }
  if (descriptors->empty()) *descriptors = cv::Mat(0, 128, CV_32F);
}

void SiftStereoMatcher::fillPointAndKey(const StereoCamera& cam, double u, double v, double d,
                                        const cv::KeyPoint& key, const float* descriptor,
                                        StereoFeature* f) const {
  f->P = cam.triangulate(u, v, d);
  f->C = pointCovariance(cam, u, v, d);
  f->scale = key.size;
  f->orientation = static_cast<float>(key.angle * M_PI / 180.0);
  for (int k = 0; k < 128; ++k)
    f->descriptor[k] =
        static_cast<uint8_t>(std::min(255.f, std::max(0.f, std::round(descriptor[k]))));
}

void SiftStereoMatcher::extractPair(const cv::Mat& left, const cv::Mat& right,
                                    std::vector<cv::KeyPoint>* kl, cv::Mat* dl,
                                    std::vector<cv::KeyPoint>* kr, cv::Mat* dr) const {
  auto right_job = std::async(std::launch::async, [&] { extract(right, kr, dr); });
  extract(left, kl, dl);
  right_job.get();
}

Eigen::Matrix3d SiftStereoMatcher::pointCovariance(const StereoCamera& cam, double u, double v,
                                                   double d) const {
  const Eigen::Matrix3d J = cam.triangulationJacobian(u, v, d);
  const double sp2 = params_.pixel_sigma * params_.pixel_sigma;
  const Eigen::Vector3d var(sp2, sp2, params_.disparity_sigma * params_.disparity_sigma);
  return J * var.asDiagonal() * J.transpose();
}

StereoFrame SiftStereoMatcher::match(const cv::Mat& left_in, const cv::Mat& right_in,
                                     const StereoCamera& cam, StereoMatchStats* stats) const {
  const cv::Mat left = toGrey(left_in, "left"), right = toGrey(right_in, "right");
  if (left.size() != right.size())
    throw std::invalid_argument("left and right images differ in size");
  if (cam.fx <= 0 || cam.baseline <= 0)
    throw std::invalid_argument("stereo camera has no focal length or baseline");
  StereoMatchStats local;
  StereoMatchStats& st = stats ? *stats : local;
  st = StereoMatchStats();
  const SiftStereoParams& p = params_;

  auto t0 = Clock::now();
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  extractPair(left, right, &kl, &dl, &kr, &dr);
  st.extract_ms = msSince(t0);

  t0 = Clock::now();
  // Right keypoints sorted by row for the epipolar (same-row) search.
  std::vector<int> order(kr.size());
  for (size_t j = 0; j < kr.size(); ++j) order[j] = static_cast<int>(j);
  std::sort(order.begin(), order.end(), [&](int a, int b) { return kr[a].pt.y < kr[b].pt.y; });
  std::vector<float> rows(order.size());
  for (size_t j = 0; j < order.size(); ++j) rows[j] = kr[order[j]].pt.y;

  std::vector<Candidate> cands;
  for (size_t i = 0; i < kl.size(); ++i) {
    const cv::KeyPoint& a = kl[i];
    auto lo = std::lower_bound(rows.begin(), rows.end(), a.pt.y - p.row_tolerance);
    auto hi = std::upper_bound(rows.begin(), rows.end(), a.pt.y + p.row_tolerance);
    for (auto it = lo; it != hi; ++it) {
      const int j = order[it - rows.begin()];
      const cv::KeyPoint& b = kr[j];
      const double d = a.pt.x - b.pt.x;
      if (d < p.min_disparity || d > p.max_disparity || !scaleCompatible(a, b, p.max_scale_ratio))
        continue;
      cands.push_back({static_cast<int>(i), j,
                       descriptorDistance(dl.ptr<float>(static_cast<int>(i)), dr.ptr<float>(j))});
    }
  }
  const auto pairs = uniqueLocations(
      selectMatches(cands, static_cast<int>(kl.size()), static_cast<int>(kr.size()), p, &st), kl);

  StereoFrame frame;
  frame.left_keypoints = static_cast<int>(kl.size());
  frame.right_keypoints = static_cast<int>(kr.size());
  frame.features.reserve(pairs.size());
  const auto t_checks = Clock::now();
  for (const auto& [i, j] : pairs) {
    const cv::KeyPoint& a = kl[i];
    const cv::KeyPoint& b = kr[j];
    double d = a.pt.x - b.pt.x;
    if (p.uniqueness_ratio > 0 && ambiguousDisparity(left, right, a.pt.x, a.pt.y, d, p)) {
      ++st.ambiguous;
      continue;
    }
    if (p.subpixel && refineDisparity(left, right, a.pt.x, a.pt.y, d, p, &d)) ++st.subpixel_refined;
    if (d < p.min_disparity || d > p.max_disparity) continue;
    StereoFeature f;
    f.u_left = a.pt.x;
    f.v_left = a.pt.y;
    f.u_right = static_cast<float>(a.pt.x - d);
    f.v_right = b.pt.y;
    fillPointAndKey(cam, a.pt.x, a.pt.y, d, a, dl.ptr<float>(i), &f);
    frame.features.push_back(f);
  }
  st.checks_ms = msSince(t_checks);
  sortFeatures(&frame.features);
  st.match_ms = msSince(t0);
  return frame;
}

StereoFrame SiftStereoMatcher::matchUnrectified(const cv::Mat& left_in, const cv::Mat& right_in,
                                                const StereoRectification& rect,
                                                StereoMatchStats* stats) const {
  const cv::Mat left = toGrey(left_in, "left"), right = toGrey(right_in, "right");
  if (left.size() != right.size())
    throw std::invalid_argument("left and right images differ in size");
  if (left.size() != rect.calibration().size)
    throw std::invalid_argument("image size differs from the calibration's image size");
  StereoMatchStats local;
  StereoMatchStats& st = stats ? *stats : local;
  st = StereoMatchStats();
  const SiftStereoParams& p = params_;
  const StereoCamera& cam = rect.camera();

  auto t0 = Clock::now();
  std::vector<cv::KeyPoint> kl, kr;
  cv::Mat dl, dr;
  extractPair(left, right, &kl, &dl, &kr, &dr);
  st.extract_ms = msSince(t0);

  t0 = Clock::now();
  std::vector<cv::Point2f> pl, pr;
  for (const auto& k : kl) pl.push_back(k.pt);
  for (const auto& k : kr) pr.push_back(k.pt);
  const auto ul = rect.undistortLeft(pl), ur = rect.undistortRight(pr);
  const auto rl = rect.rectifyLeft(pl), rr = rect.rectifyRight(pr);
  std::vector<Candidate> cands;
  for (size_t i = 0; i < kl.size(); ++i) {
    for (size_t j = 0; j < kr.size(); ++j) {
      const double d = rl[i].x - rr[j].x;
      if (d < p.min_disparity || d > p.max_disparity) continue;
      if (std::abs(rl[i].y - rr[j].y) > 4 * p.epipolar_tolerance + 4) continue;  // quick reject
      if (rect.epipolarDistance(ul[i], ur[j]) > p.epipolar_tolerance) continue;
      if (!scaleCompatible(kl[i], kr[j], p.max_scale_ratio)) continue;
      cands.push_back({static_cast<int>(i), static_cast<int>(j),
                       descriptorDistance(dl.ptr<float>(static_cast<int>(i)),
                                          dr.ptr<float>(static_cast<int>(j)))});
    }
  }
  const auto pairs = uniqueLocations(
      selectMatches(cands, static_cast<int>(kl.size()), static_cast<int>(kr.size()), p, &st), kl);
  // Rectified images for the checks along rectified rows (uniqueness, subpixel disparity).
  cv::Mat left_rect, right_rect;
  if ((p.uniqueness_ratio > 0 || p.subpixel) && !pairs.empty())
    rect.rectifyImages(left, right, &left_rect, &right_rect);
  StereoFrame frame;
  frame.left_keypoints = static_cast<int>(kl.size());
  frame.right_keypoints = static_cast<int>(kr.size());
  const auto t_checks = Clock::now();
  for (const auto& [i, j] : pairs) {
    double d = rl[i].x - rr[j].x;
    if (p.uniqueness_ratio > 0 &&
        ambiguousDisparity(left_rect, right_rect, rl[i].x, rl[i].y, d, p)) {
      ++st.ambiguous;
      continue;
    }
    if (p.subpixel && refineDisparity(left_rect, right_rect, rl[i].x, rl[i].y, d, p, &d))
      ++st.subpixel_refined;
    if (d < p.min_disparity || d > p.max_disparity) continue;
    StereoFeature f;
    f.u_left = rl[i].x;
    f.v_left = rl[i].y;
    f.u_right = static_cast<float>(rl[i].x - d);
    f.v_right = rr[j].y;
    fillPointAndKey(cam, f.u_left, f.v_left, d, kl[i], dl.ptr<float>(i), &f);
    frame.features.push_back(f);
  }
  st.checks_ms = msSince(t_checks);
  sortFeatures(&frame.features);
  st.match_ms = msSince(t0);
  return frame;
}

cv::Mat drawStereoMatches(const cv::Mat& left, const cv::Mat& right, const StereoFrame& frame) {
  cv::Mat l = left, r = right;
  if (l.channels() == 1) cv::cvtColor(left, l, cv::COLOR_GRAY2BGR);
  if (r.channels() == 1) cv::cvtColor(right, r, cv::COLOR_GRAY2BGR);
  cv::Mat out;
  cv::hconcat(l, r, out);
  const float off = static_cast<float>(l.cols);
  for (const StereoFeature& f : frame.features) {
    // Colour by depth: near = red, far = blue (0.5 m .. 8 m).
    const double t = std::min(1.0, std::max(0.0, (f.P.z() - 0.5) / 7.5));
    const cv::Scalar colour(255 * t, 80, 255 * (1 - t));
    const cv::Point2f a(f.u_left, f.v_left), b(f.u_right + off, f.v_right);
    cv::circle(out, a, 2, colour, 1, cv::LINE_AA);
    cv::circle(out, b, 2, colour, 1, cv::LINE_AA);
    cv::line(out, a, b, colour, 1, cv::LINE_AA);
  }
  return out;
}

}  // namespace sigma
