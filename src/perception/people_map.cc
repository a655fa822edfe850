#include "perception/people_map.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace sigma {
namespace perception {

bool Grid::cellOf(double x, double y, int* cx, int* cy) const {
  const double fx = (x - origin_x) / resolution, fy = (y - origin_y) / resolution;
  if (fx < 0 || fy < 0) return false;
  *cx = static_cast<int>(fx);
  *cy = static_cast<int>(fy);
  return *cx < width && *cy < height;
}

PeopleMap::PeopleMap(const Grid& m, const SkinModel& skin, const PeopleMapParams& p)
    : map_(m), skin_(skin), params_(p) {
  if (m.width <= 0 || m.height <= 0 || !(m.resolution > 0) ||
      m.cells.size() != static_cast<size_t>(m.width) * m.height)
    throw std::runtime_error("people map: the static map is empty or inconsistent");
  // Allowed = known, not occupied and farther than wall_margin from every occupied cell.
  cv::Mat obstacles(m.height, m.width, CV_8UC1), unknown(m.height, m.width, CV_8UC1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const signed char c = m.at(x, y);
      obstacles.at<uchar>(y, x) = c >= p.occupied_threshold ? 0 : 255;  // 0 = obstacle
      unknown.at<uchar>(y, x) = c < 0 ? 1 : 0;
    }
  cv::Mat dist;
  cv::distanceTransform(obstacles, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE);
  allowed_ = cv::Mat(m.height, m.width, CV_8UC1);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      allowed_.at<uchar>(y, x) =
          !unknown.at<uchar>(y, x) && dist.at<float>(y, x) * m.resolution > p.wall_margin ? 1 : 0;
  p_ = cv::Mat(m.height, m.width, CV_32FC1, cv::Scalar(0));
}

void PeopleMap::decayTo(double t) {
  if (have_t_ && t > t_ && params_.decay_time > 0) p_ *= std::exp(-(t - t_) / params_.decay_time);
  if (!have_t_ || t > t_) t_ = t;
  have_t_ = true;
}

PeopleMapStats PeopleMap::update(double t, const cv::Mat& bgr, const cv::Mat& depth,
                                 const Intrinsics& K, const Eigen::Isometry3d& T_map_cam,
                                 const Grid* live) {
  if (bgr.type() != CV_8UC3)
    throw std::runtime_error("people map: the image must be 8-bit BGR (3 channels)");
  if (depth.empty() || depth.type() != CV_32FC1 || depth.size() != bgr.size())
    throw std::runtime_error("people map: depth must be CV_32FC1 metres of the image's size");
  decayTo(t);
  const PeopleMapParams& P = params_;
  cv::Mat mask = skinProbability(bgr, skin_) > P.skin_threshold;
  mask = majorityFilter(mask, std::max(1, P.majority_window | 1));
  PeopleMapStats st;
  cv::Mat count(p_.size(), CV_32FC1, cv::Scalar(0));
  const int step = std::max(1, P.pixel_step);
  for (int v = 0; v < mask.rows; v += step) {
    const uchar* m = mask.ptr<uchar>(v);
    const float* d = depth.ptr<float>(v);
    for (int u = 0; u < mask.cols; u += step) {
      if (!m[u]) continue;
      ++st.skin_points;
      const double z = d[u];
      if (!(std::isfinite(z) && z >= P.min_range && z <= P.max_range)) {
        ++st.rejected_range;
        continue;
      }
      const Eigen::Vector3d pw = T_map_cam * Eigen::Vector3d((u - K.cx) * z / K.fx, (v - K.cy) * z / K.fy, z);
      if (pw.z() < P.min_height || pw.z() > P.max_height) {
        ++st.rejected_range;
        continue;
      }
      int cx, cy;
      if (!map_.cellOf(pw.x(), pw.y(), &cx, &cy) || !allowed_.at<uchar>(cy, cx)) {
        ++st.rejected_static;
        continue;
      }
      if (live) {
        int lx, ly;
        if (live->cellOf(pw.x(), pw.y(), &lx, &ly) && live->at(lx, ly) == 0) {
          ++st.rejected_live;
          continue;
        }
      }
      count.at<float>(cy, cx) += 1.f;
      ++st.used;
    }
  }
  const float g = static_cast<float>(P.gain), inv_sat = static_cast<float>(1.0 / P.saturation);
  for (int y = 0; y < p_.rows; ++y) {
    float* pp = p_.ptr<float>(y);
    const float* c = count.ptr<float>(y);
    for (int x = 0; x < p_.cols; ++x)
      if (c[x] > 0) pp[x] += (1.f - pp[x]) * g * std::min(1.f, c[x] * inv_sat);
  }
  return st;
}

Grid PeopleMap::toGrid() const {
  Grid g = map_;
  for (int y = 0; y < g.height; ++y)
    for (int x = 0; x < g.width; ++x)
      g.cells[static_cast<size_t>(y) * g.width + x] =
          allowed_.at<uchar>(y, x)
              ? static_cast<signed char>(std::lround(100.0 * std::min(1.f, p_.at<float>(y, x))))
              : static_cast<signed char>(-1);
  return g;
}

std::vector<PersonCluster> PeopleMap::clusters() const {
  cv::Mat s;
  const double sig = params_.smooth_sigma / map_.resolution;
  if (sig > 0.3) {
    // Mass-preserving blur, rescaled so an isolated saturated cell keeps its peak comparable:
    // normalise by the blur of a single cell.
    cv::GaussianBlur(p_, s, cv::Size(0, 0), sig, sig, cv::BORDER_CONSTANT);
    cv::Mat one(p_.size(), CV_32FC1, cv::Scalar(0)), b;
    one.at<float>(one.rows / 2, one.cols / 2) = 1.f;
    cv::GaussianBlur(one, b, cv::Size(0, 0), sig, sig, cv::BORDER_CONSTANT);
    double peak;
    cv::minMaxLoc(b, nullptr, &peak);
    s *= 0.25 / std::max(1e-9, peak);  // a 2 x 2 patch of P = 1 reaches ~1
  } else {
    s = p_.clone();
  }
  cv::Mat bin = s > params_.cluster_threshold;
  cv::Mat labels;
  const int n = cv::connectedComponents(bin, labels, 8, CV_32S);
  std::vector<PersonCluster> cl(std::max(0, n - 1));
  std::vector<Eigen::Vector2d> acc(cl.size(), Eigen::Vector2d::Zero());
  for (int y = 0; y < p_.rows; ++y)
    for (int x = 0; x < p_.cols; ++x) {
      const int l = labels.at<int>(y, x);
      if (l == 0) continue;
      const double w = p_.at<float>(y, x) + 1e-6;
      PersonCluster& c = cl[l - 1];
      c.weight += w;
      ++c.cells;
      acc[l - 1] += w * Eigen::Vector2d(map_.origin_x + (x + 0.5) * map_.resolution,
                                        map_.origin_y + (y + 0.5) * map_.resolution);
    }
  for (size_t i = 0; i < cl.size(); ++i) cl[i].position = acc[i] / cl[i].weight;
  // Single-linkage merge of clusters closer than merge_distance: a group's position is the mean
  // of its blobs' centres (each person's blob counts once, however often it was seen).
  std::vector<int> members(cl.size(), 1);
  bool merged = true;
  while (merged) {
    merged = false;
    for (size_t i = 0; i < cl.size() && !merged; ++i)
      for (size_t j = i + 1; j < cl.size() && !merged; ++j)
        if ((cl[i].position - cl[j].position).norm() < params_.merge_distance) {
          const double mi = members[i], mj = members[j];
          cl[i].position = (mi * cl[i].position + mj * cl[j].position) / (mi + mj);
          cl[i].weight += cl[j].weight;
          cl[i].cells += cl[j].cells;
          members[i] += members[j];
          cl.erase(cl.begin() + j);
          members.erase(members.begin() + j);
          merged = true;
        }
  }
  std::sort(cl.begin(), cl.end(),
            [](const PersonCluster& a, const PersonCluster& b) { return a.weight > b.weight; });
  return cl;
}

}  // namespace perception
}  // namespace sigma
