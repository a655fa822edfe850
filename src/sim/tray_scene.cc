#include "sim/tray_scene.h"

#include <cmath>
#include <cstring>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

namespace sigma {
namespace sim {
namespace {

cv::Scalar hsvToBgr(double h, double s, double v) {
  h = std::fmod(h, 360.0);
  if (h < 0) h += 360;
  const double c = v * s, hp = h / 60.0, x = c * (1 - std::abs(std::fmod(hp, 2.0) - 1));
  double r = 0, g = 0, b = 0;
  if (hp < 1) { r = c; g = x; }
  else if (hp < 2) { r = x; g = c; }
  else if (hp < 3) { g = c; b = x; }
  else if (hp < 4) { g = x; b = c; }
  else if (hp < 5) { r = x; b = c; }
  else { r = c; b = x; }
  const double m = v - c;
  return cv::Scalar(255 * (b + m), 255 * (g + m), 255 * (r + m));
}

bool taken(const TrayScene& s, size_t item, double t) {
  for (const TrayTake& k : s.takes)
    if (k.item == static_cast<int>(item) && t >= k.time) return true;
  return false;
}

void drawItems(const TrayScene& s, double t, cv::Mat* img) {
  for (size_t i = 0; i < s.items.size(); ++i) {
    if (taken(s, i, t)) continue;
    const TrayItem& it = s.items[i];
    cv::ellipse(*img, it.center, it.axes, 0, 0, 360, hsvToBgr(it.hue, it.saturation, it.value),
                cv::FILLED, cv::LINE_8);
  }
}

}  // namespace

double TrayScene::foodShare(double t) const {
  cv::Mat m(size, CV_8UC1, cv::Scalar(0));
  for (size_t i = 0; i < items.size(); ++i)
    if (!taken(*this, i, t))
      cv::ellipse(m, items[i].center, items[i].axes, 0, 0, 360, cv::Scalar(255), cv::FILLED,
                  cv::LINE_8);
  return static_cast<double>(cv::countNonZero(m)) / m.total();
}

cv::Mat TrayScene::render(double t, unsigned seed) const {
  cv::Mat img(size, CV_8UC3, cv::Scalar(tray_grey, tray_grey, tray_grey));
  drawItems(*this, t, &img);
  // Hands: every pass in view during [time - d/2, time + d/2]; a take reaches its item.
  auto hand = [&](double when, cv::Point target) {
    const double ph = (t - (when - 0.5 * hand_duration)) / hand_duration;  // 0..1
    if (ph < 0 || ph > 1) return;
    const double reach = std::sin(M_PI * ph);  // in and back out
    const cv::Point start(target.x, size.height + 30);
    const cv::Point p(static_cast<int>(start.x + reach * (target.x - start.x)),
                      static_cast<int>(start.y + reach * (target.y - start.y)));
    const cv::Scalar skin = hsvToBgr(11, 0.5, 0.7), sleeve = hsvToBgr(220, 0.5, 0.5);
    cv::line(img, p, cv::Point(p.x, size.height + 40), sleeve, 22);
    cv::ellipse(img, p, cv::Size(14, 18), 0, 0, 360, skin, cv::FILLED);
  };
  for (double h : hands) hand(h, cv::Point(size.width / 2, size.height / 2));
  for (const TrayTake& k : takes)
    if (k.item >= 0 && k.item < static_cast<int>(items.size())) hand(k.time, items[k.item].center);
  if (noise > 0) {
    uint64_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    cv::RNG rng(bits ^ (static_cast<uint64_t>(seed) * 0x9E3779B97F4A7C15ull));
    cv::Mat n(img.size(), CV_16SC3);
    rng.fill(n, cv::RNG::NORMAL, 0, noise);
    cv::Mat f;
    img.convertTo(f, CV_16SC3);
    f += n;
    f.convertTo(img, CV_8UC3);
  }
  return img;
}

TrayScene loadTrayScene(const std::string& path) {
  TrayScene s;
  YAML::Node root;
  auto fail = [&](const YAML::Node& n, const std::string& what) {
    throw std::runtime_error(path + ":" + std::to_string(n.Mark().line + 1) + ": " + what);
  };
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ":0: cannot read the tray scene file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  try {
    if (!root.IsMap()) throw std::runtime_error(path + ":1: the tray scene must be a YAML map");
    if (root["size"]) s.size = cv::Size(root["size"][0].as<int>(), root["size"][1].as<int>());
    if (s.size.width < 8 || s.size.height < 8) fail(root["size"], "'size' must be >= 8 x 8");
    if (root["tray_grey"]) s.tray_grey = root["tray_grey"].as<int>();
    if (root["noise"]) s.noise = root["noise"].as<double>();
    if (root["hand_duration"]) s.hand_duration = root["hand_duration"].as<double>();
    for (const YAML::Node& n : root["items"]) {
      TrayItem it;
      if (!n["center"] || !n["axes"]) fail(n, "an item needs 'center' and 'axes'");
      it.center = cv::Point(n["center"][0].as<int>(), n["center"][1].as<int>());
      it.axes = cv::Size(n["axes"][0].as<int>(), n["axes"][1].as<int>());
      if (n["color"]) {
        it.hue = n["color"][0].as<double>();
        it.saturation = n["color"][1].as<double>();
        it.value = n["color"][2].as<double>();
      }
      s.items.push_back(it);
    }
    for (const YAML::Node& n : root["hands"]) s.hands.push_back(n.as<double>());
    for (const YAML::Node& n : root["takes"]) {
      TrayTake k;
      if (!n["time"] || !n["item"]) fail(n, "a take needs 'time' and 'item'");
      k.time = n["time"].as<double>();
      k.item = n["item"].as<int>();
      if (k.item < 0 || k.item >= static_cast<int>(s.items.size()))
        fail(n, "take 'item' " + std::to_string(k.item) + " does not exist");
      s.takes.push_back(k);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return s;
}

}  // namespace sim
}  // namespace sigma
