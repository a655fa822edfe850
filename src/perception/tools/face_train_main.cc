// face_train: fits the skin colour model (Appendix A: per-channel mean and std of hand-picked
// skin pixels) and writes the face detector's parameter YAML (~skin_model).
//   rosrun sigma_robot face_train --image IMG --mask MASK [--out skin.yaml]
//       MASK: an image of IMG's size, non-zero = skin
//   rosrun sigma_robot face_train --points POINTS.yaml [--image IMG] [--out skin.yaml]
//       POINTS.yaml: {image: IMG (relative to the YAML file), points: [[x, y], ...]} (pixels,
//       e.g. clicked in an image viewer; the thesis used 40-50)
// Prints one JSON line with the fitted model and the number of pixels.
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include "common/cli_args.h"
#include "perception/skin_model.h"

namespace sp = sigma::perception;

namespace {
int usage() {
  std::cerr << "usage: face_train --image IMG --mask MASK [--out skin.yaml]\n"
               "       face_train --points POINTS.yaml [--image IMG] [--out skin.yaml]\n";
  return 2;
}
sp::Hsv hsvAt(const cv::Mat& bgr, int x, int y) {
  const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
  return sp::rgbToHsv(p[2], p[1], p[0]);
}
cv::Mat readColor(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw std::runtime_error(path + ": cannot read the image");
  return m;
}
}  // namespace

int main(int argc, char** argv) {
  std::string image, mask, points, out = "skin_model.yaml";
  try {
    for (sigma::ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--image") image = a.value();
      else if (f == "--mask") mask = a.value();
      else if (f == "--points") points = a.value();
      else if (f == "--out") out = a.value();
      else if (f == "-h" || f == "--help") return usage();
      else throw std::invalid_argument("unknown option " + f);
    }
    if (mask.empty() == points.empty()) return usage();
    std::vector<sp::Hsv> samples;
    if (!mask.empty()) {
      if (image.empty()) return usage();
      const cv::Mat img = readColor(image);
      const cv::Mat m = cv::imread(mask, cv::IMREAD_GRAYSCALE);
      if (m.empty()) throw std::runtime_error(mask + ": cannot read the mask image");
      if (m.size() != img.size())
        throw std::runtime_error(mask + ": the mask's size differs from " + image + "'s");
      for (int y = 0; y < img.rows; ++y)
        for (int x = 0; x < img.cols; ++x)
          if (m.at<uchar>(y, x)) samples.push_back(hsvAt(img, x, y));
    } else {
      YAML::Node root;
      try {
        root = YAML::LoadFile(points);
      } catch (const YAML::Exception& e) {
        throw std::runtime_error(points + ": " + e.msg);
      }
      if (image.empty()) {
        if (!root["image"]) throw std::runtime_error(points + ": no 'image' key and no --image");
        image = root["image"].as<std::string>();
        const size_t slash = points.rfind('/');
        if (image[0] != '/' && slash != std::string::npos) image = points.substr(0, slash + 1) + image;
      }
      const cv::Mat img = readColor(image);
      if (!root["points"] || !root["points"].IsSequence())
        throw std::runtime_error(points + ": 'points' must be a list of [x, y]");
      for (const YAML::Node& p : root["points"]) {
        if (!p.IsSequence() || p.size() != 2)
          throw std::runtime_error(points + ":" + std::to_string(p.Mark().line + 1) +
                                   ": each point must be [x, y]");
        const int x = p[0].as<int>(), y = p[1].as<int>();
        if (x < 0 || y < 0 || x >= img.cols || y >= img.rows)
          throw std::runtime_error(points + ":" + std::to_string(p.Mark().line + 1) +
                                   ": point outside the image " + image);
        samples.push_back(hsvAt(img, x, y));
      }
    }
    const sp::SkinModel m = sp::fitSkinModel(samples);
    sp::saveSkinModel(m, out, "face_train: " + std::to_string(samples.size()) + " pixels of " + image);
    std::printf("{\"pixels\": %zu, \"h_mean\": %.3f, \"h_sigma\": %.3f, \"s_mean\": %.4f, "
                "\"s_sigma\": %.4f, \"v_mean\": %.4f, \"v_sigma\": %.4f, \"out\": \"%s\"}\n",
                samples.size(), m.h_mean, m.h_sigma, m.s_mean, m.s_sigma, m.v_mean, m.v_sigma,
                out.c_str());
  } catch (const std::exception& e) {
    std::cerr << "face_train: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
