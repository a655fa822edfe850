#include "nav/floor_model.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <yaml-cpp/yaml.h>

#include "common/atomic_file.h"

namespace sigma {
namespace nav {

double FloorModel::expected(int i, double tilt) const {
  const FloorRow& r = row_[i];
  if (basis == "sincos") return r.slope * std::sin(tilt) + r.intercept * std::cos(tilt);
  return r.slope * tilt + r.intercept;
}

double FloorModel::sigma(int i, double tilt) const {
  const FloorRow& r = row_[i];
  return std::max(min_sigma, r.sigma_slope * tilt + r.sigma_intercept);
}

double FloorModel::score(int i, double tilt, double d) const {
  if (i < 0 || i >= rows_ || !row_[i].valid || !(d > 0)) return 0;
  const double e = (d - expected(i, tilt)) / sigma(i, tilt);
  return std::exp(-0.5 * e * e);
}

namespace {
cv::Mat toFloat(const cv::Mat& disparity) {
  if (disparity.type() == CV_32F) return disparity;
  if (disparity.type() == CV_16S) {
    cv::Mat f;
    disparity.convertTo(f, CV_32F, 1.0 / 16);
    return f;
  }
  throw std::invalid_argument("floor model: disparity must be CV_32F or CV_16S (x16)");
}
}  // namespace

void FloorModel::floorMask(const cv::Mat& disparity, double tilt, cv::Mat* mask) const {
  if (disparity.rows != rows_ || disparity.cols != cols_)
    throw std::invalid_argument("floor model is for " + std::to_string(cols_) + "x" +
                                std::to_string(rows_) + " images, got " +
                                std::to_string(disparity.cols) + "x" + std::to_string(disparity.rows));
  const cv::Mat d = toFloat(disparity);
  mask->create(rows_, cols_, CV_8U);
  for (int i = 0; i < rows_; ++i) {
    unsigned char* out = mask->ptr<unsigned char>(i);
    const float* in = d.ptr<float>(i);
    if (!row_[i].valid) {
      std::fill(out, out + cols_, 0);
      continue;
    }
    // score > t  <=>  |x - m| < s * sqrt(-2 ln t): one interval per row.
    const double m = expected(i, tilt), half = sigma(i, tilt) * std::sqrt(-2.0 * std::log(threshold));
    for (int j = 0; j < cols_; ++j) out[j] = (in[j] > 0 && std::abs(in[j] - m) < half) ? 255 : 0;
  }
}

void FloorModel::write(const std::string& path) const {
  YAML::Emitter y;
  y.SetDoublePrecision(10);
  y << YAML::BeginMap;
  y << YAML::Key << "floor_model" << YAML::Value << 1;
  y << YAML::Key << "camera" << YAML::Value << camera;
  y << YAML::Key << "rows" << YAML::Value << rows_ << YAML::Key << "cols" << YAML::Value << cols_;
  y << YAML::Key << "threshold" << YAML::Value << threshold;
  y << YAML::Key << "basis" << YAML::Value << basis;
  y << YAML::Key << "min_sigma" << YAML::Value << min_sigma;
  y << YAML::Key << "tilt_range" << YAML::Value << YAML::Flow << YAML::BeginSeq << tilt_min
    << tilt_max << YAML::EndSeq;
  y << YAML::Key << "rows_model" << YAML::Comment("[row, tilts, slope, intercept, sigma_slope, sigma_intercept]")
    << YAML::Value << YAML::BeginSeq;
  for (int i = 0; i < rows_; ++i) {
    const FloorRow& r = row_[i];
    if (!r.valid) continue;
    y << YAML::Flow << YAML::BeginSeq << i << r.tilts << r.slope << r.intercept << r.sigma_slope
      << r.sigma_intercept << YAML::EndSeq;
  }
  y << YAML::EndSeq << YAML::EndMap;
  AtomicFile f(path);
  f.stream() << "# Floor disparity model (src/nav/floor_model.h), per row: mean and std of the\n"
                "# floor disparity [px] as lines in the head tilt [rad].\n"
             << y.c_str() << "\n";
  f.commit();
}

FloorModel FloorModel::read(const std::string& path) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(path);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read floor model: " + e.what());
  }
  try {
    if (!y["floor_model"]) throw std::runtime_error("not a floor model (no 'floor_model' key)");
    FloorModel m(y["rows"].as<int>(), y["cols"].as<int>());
    if (m.rows_ <= 0 || m.cols_ <= 0) throw std::runtime_error("rows/cols must be > 0");
    m.threshold = y["threshold"].as<double>();
    if (!(m.threshold > 0 && m.threshold < 1)) throw std::runtime_error("threshold must be in (0, 1)");
    m.min_sigma = y["min_sigma"].as<double>();
    if (y["basis"]) m.basis = y["basis"].as<std::string>();
    if (m.basis != "line" && m.basis != "sincos")
      throw std::runtime_error("basis must be line or sincos, got '" + m.basis + "'");
    if (y["camera"]) m.camera = y["camera"].as<std::string>();
    if (y["tilt_range"]) {
      m.tilt_min = y["tilt_range"][0].as<double>();
      m.tilt_max = y["tilt_range"][1].as<double>();
    }
    int n = 0;
    for (const auto& r : y["rows_model"]) {
      if (r.size() != 6) throw std::runtime_error("a rows_model entry needs 6 numbers");
      const int i = r[0].as<int>();
      if (i < 0 || i >= m.rows_) throw std::runtime_error("row " + std::to_string(i) + " out of range");
      FloorRow& fr = m.row_[i];
      fr.valid = true;
      fr.tilts = r[1].as<int>();
      fr.slope = r[2].as<double>();
      fr.intercept = r[3].as<double>();
      fr.sigma_slope = r[4].as<double>();
      fr.sigma_intercept = r[5].as<double>();
      ++n;
    }
    if (n == 0) throw std::runtime_error("no trained rows");
    return m;
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": bad floor model: " + e.what());
  }
}

int FloorModelTrainer::tiltIndex(double tilt) {
  for (size_t k = 0; k < tilts_.size(); ++k)
    if (std::abs(tilts_[k] - tilt) < 1e-3) return static_cast<int>(k);
  tilts_.push_back(tilt);
  stats_.emplace_back(rows_);
  return static_cast<int>(tilts_.size() - 1);
}

void FloorModelTrainer::addSample(int row, double tilt, double d) {
  if (row < 0 || row >= rows_ || !(d > 0)) return;
  Stats& s = stats_[tiltIndex(tilt)][row];
  s.n += 1;
  s.sum += d;
  s.sum2 += d * d;
}

void FloorModelTrainer::addView(const cv::Mat& disparity, const cv::Mat& floor, double tilt) {
  if (disparity.rows != rows_ || disparity.cols != cols_ || floor.size() != disparity.size() ||
      floor.type() != CV_8U)
    throw std::invalid_argument("FloorModelTrainer: disparity and floor mask must be " +
                                std::to_string(cols_) + "x" + std::to_string(rows_) +
                                " (floor CV_8UC1)");
  const cv::Mat d = toFloat(disparity);
  for (int i = 0; i < rows_; ++i) {
    const float* in = d.ptr<float>(i);
    const unsigned char* f = floor.ptr<unsigned char>(i);
    for (int j = 0; j < cols_; ++j)
      if (f[j] && in[j] > 0) addSample(i, tilt, in[j]);
  }
}

FloorModel FloorModelTrainer::fit(int min_tilts, int min_samples, const std::string& basis) const {
  if (basis != "line" && basis != "sincos")
    throw std::invalid_argument("floor model basis must be line or sincos, got '" + basis + "'");
  FloorModel m(rows_, cols_);
  m.basis = basis;
  const bool sc = basis == "sincos";
  if (!tilts_.empty()) {
    m.tilt_min = *std::min_element(tilts_.begin(), tilts_.end());
    m.tilt_max = *std::max_element(tilts_.begin(), tilts_.end());
  }
  for (int i = 0; i < rows_; ++i) {
    std::vector<double> t, mean, sd;
    for (size_t k = 0; k < tilts_.size(); ++k) {
      const Stats& s = stats_[k][i];
      if (s.n < min_samples) continue;
      const double mu = s.sum / s.n;
      t.push_back(tilts_[k]);
      mean.push_back(mu);
      sd.push_back(std::sqrt(std::max(0.0, s.sum2 / s.n - mu * mu)));
    }
    if (static_cast<int>(t.size()) < std::max(2, min_tilts)) continue;
    // Least squares v ~ a f1(t) + b f2(t) (2 x 2 normal equations).
    auto fit2 = [&t](const std::vector<double>& v, bool sincos, double* a, double* b) {
      double s11 = 0, s12 = 0, s22 = 0, s1v = 0, s2v = 0;
      for (size_t k = 0; k < t.size(); ++k) {
        const double f1 = sincos ? std::sin(t[k]) : t[k], f2 = sincos ? std::cos(t[k]) : 1.0;
        s11 += f1 * f1;
        s12 += f1 * f2;
        s22 += f2 * f2;
        s1v += f1 * v[k];
        s2v += f2 * v[k];
      }
      const double den = s11 * s22 - s12 * s12;
      if (std::abs(den) < 1e-12) {
        *a = 0;
        *b = s22 > 0 ? s2v / s22 : 0;
        return;
      }
      *a = (s22 * s1v - s12 * s2v) / den;
      *b = (s11 * s2v - s12 * s1v) / den;
    };
    FloorRow& r = m.row(i);
    fit2(mean, sc, &r.slope, &r.intercept);
    fit2(sd, false, &r.sigma_slope, &r.sigma_intercept);
    r.tilts = static_cast<int>(t.size());
    r.valid = true;
  }
  return m;
}

}  // namespace nav
}  // namespace sigma
