#include "perception/skin_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "common/atomic_file.h"

namespace sigma {
namespace perception {

Hsv rgbToHsv(int r, int g, int b) {
  const int mx = std::max(r, std::max(g, b)), mn = std::min(r, std::min(g, b));
  Hsv c;
  c.v = mx / 255.0;
  if (mx == 0 || mx == mn) return c;
  const double d = mx - mn;
  c.s = d / mx;
  double h;
  if (mx == r)
    h = (g - b) / d;
  else if (mx == g)
    h = 2.0 + (b - r) / d;
  else
    h = 4.0 + (r - g) / d;
  h *= 60.0;
  if (h < 0) h += 360.0;
  c.h = h;
  return c;
}

double SkinModel::probability(const Hsv& c) const {
  double dh = std::fmod(std::abs(c.h - h_mean), 360.0);
  if (dh > 180) dh = 360 - dh;
  return peakGaussian(dh, 0, h_sigma) * peakGaussian(c.s, s_mean, s_sigma) *
         peakGaussian(c.v, v_mean, v_sigma);
}

void SkinModel::validate(const std::string& what) const {
  auto bad = [&](const std::string& m) { throw std::runtime_error(what + ": " + m); };
  if (!(h_sigma > 0) || !(s_sigma > 0) || !(v_sigma > 0)) bad("every sigma must be > 0");
  if (!(h_mean >= 0 && h_mean < 360)) bad("h_mean must be in [0, 360) degrees");
  if (!(s_mean >= 0 && s_mean <= 1) || !(v_mean >= 0 && v_mean <= 1))
    bad("s_mean and v_mean must be in [0, 1]");
}

SkinModel fitSkinModel(const std::vector<Hsv>& samples, double min_sigma_deg) {
  if (samples.size() < 2)
    throw std::runtime_error("fitSkinModel: need at least 2 skin pixels, got " +
                             std::to_string(samples.size()));
  const double n = static_cast<double>(samples.size());
  double cs = 0, sn = 0, ms = 0, mv = 0;
  for (const Hsv& c : samples) {
    cs += std::cos(c.h * M_PI / 180);
    sn += std::sin(c.h * M_PI / 180);
    ms += c.s;
    mv += c.v;
  }
  ms /= n;
  mv /= n;
  double hm = std::atan2(sn, cs) * 180 / M_PI;
  if (hm < 0) hm += 360;
  double vh = 0, vs = 0, vv = 0;
  for (const Hsv& c : samples) {
    double dh = std::fmod(std::abs(c.h - hm), 360.0);
    if (dh > 180) dh = 360 - dh;
    vh += dh * dh;
    vs += (c.s - ms) * (c.s - ms);
    vv += (c.v - mv) * (c.v - mv);
  }
  SkinModel m;
  m.h_mean = hm >= 360 ? 0 : hm;
  m.s_mean = ms;
  m.v_mean = mv;
  const double floor_sv = min_sigma_deg / 36.0;
  m.h_sigma = std::max(min_sigma_deg, std::sqrt(vh / (n - 1)));
  m.s_sigma = std::max(floor_sv, std::sqrt(vs / (n - 1)));
  m.v_sigma = std::max(floor_sv, std::sqrt(vv / (n - 1)));
  return m;
}

SkinModel loadSkinModel(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the skin model file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) throw std::runtime_error(path + ": the skin model must be a YAML map");
  SkinModel m;
  auto get = [&](const char* key, double* out) {
    if (!root[key]) throw std::runtime_error(path + ": missing key '" + key + "'");
    try {
      *out = root[key].as<double>();
    } catch (const YAML::Exception&) {
      throw std::runtime_error(path + ": '" + key + "' must be a number");
    }
  };
  get("h_mean", &m.h_mean);
  get("h_sigma", &m.h_sigma);
  get("s_mean", &m.s_mean);
  get("s_sigma", &m.s_sigma);
  get("v_mean", &m.v_mean);
  get("v_sigma", &m.v_sigma);
  m.validate(path);
  return m;
}

void saveSkinModel(const SkinModel& m, const std::string& path, const std::string& comment) {
  AtomicFile f(path);
  std::ostream& o = f.stream();
  o << "# HSV skin model p(skin|H,S,V) = N_H N_S N_V (peak-1 Gaussians; H in degrees)\n";
  if (!comment.empty()) o << "# " << comment << "\n";
  o.precision(6);
  o << "h_mean: " << m.h_mean << "\nh_sigma: " << m.h_sigma << "\ns_mean: " << m.s_mean
    << "\ns_sigma: " << m.s_sigma << "\nv_mean: " << m.v_mean << "\nv_sigma: " << m.v_sigma
    << "\n";
  f.commit();
}

}  // namespace perception
}  // namespace sigma
