#include "mcl/ros/map_publisher.h"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

namespace sigma {

nav_msgs::OccupancyGrid loadOccupancyGridYaml(const std::string& yaml_path,
                                              const std::string& frame_id) {
  YAML::Node y;
  try {
    y = YAML::LoadFile(yaml_path);
  } catch (const std::exception& e) {
    throw std::runtime_error("occupancy grid " + yaml_path + ": " + e.what());
  }
  auto need = [&](const char* key) {
    if (!y[key]) throw std::runtime_error("occupancy grid " + yaml_path + ": no '" + key + "'");
    return y[key];
  };
  std::string image = need("image").as<std::string>();
  if (!image.empty() && image[0] != '/') {
    const size_t slash = yaml_path.rfind('/');
    image = (slash == std::string::npos ? std::string(".") : yaml_path.substr(0, slash)) + "/" + image;
  }
  const double res = need("resolution").as<double>();
  const YAML::Node origin = need("origin");
  if (!(res > 0) || !origin.IsSequence() || origin.size() < 2)
    throw std::runtime_error("occupancy grid " + yaml_path +
                             ": resolution must be > 0 and origin [x, y, yaw]");
  const bool negate = y["negate"] ? y["negate"].as<int>() != 0 : false;
  const double occ_th = y["occupied_thresh"] ? y["occupied_thresh"].as<double>() : 0.65;
  const double free_th = y["free_thresh"] ? y["free_thresh"].as<double>() : 0.196;
  const cv::Mat img = cv::imread(image, cv::IMREAD_GRAYSCALE);
  if (img.empty())
    throw std::runtime_error("occupancy grid " + yaml_path + ": cannot read image " + image);
  nav_msgs::OccupancyGrid g;
  g.header.frame_id = frame_id;
  g.info.resolution = static_cast<float>(res);
  g.info.width = img.cols;
  g.info.height = img.rows;
  g.info.origin.position.x = origin[0].as<double>();
  g.info.origin.position.y = origin[1].as<double>();
  const double yaw = origin.size() > 2 ? origin[2].as<double>() : 0.0;
  g.info.origin.orientation.z = std::sin(yaw / 2);
  g.info.origin.orientation.w = std::cos(yaw / 2);
  g.data.resize(static_cast<size_t>(img.cols) * img.rows);
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const double p = img.at<uint8_t>(img.rows - 1 - r, c);
      const double occ = negate ? p / 255.0 : (255.0 - p) / 255.0;
      g.data[static_cast<size_t>(r) * img.cols + c] = occ > occ_th ? 100 : occ < free_th ? 0 : -1;
    }
  return g;
}

}  // namespace sigma
