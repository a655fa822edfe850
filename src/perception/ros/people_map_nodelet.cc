// people_map nodelet (sigma_robot/PeopleMapNodelet): the people map P_p(x, t) of thesis §2.4
// (sigma::perception::PeopleMap) from a colour camera with registered depth, the static map
// and tf.
//
// Subscribes  stereo/left/image_color  sensor_msgs/Image bgr8 / rgb8
//             stereo/left/depth        sensor_msgs/Image 32FC1 [m] / 16UC1 [mm], same stamps
//             stereo/left/camera_info  sensor_msgs/CameraInfo
//             map                      nav_msgs/OccupancyGrid, the static map (made with nobody
//                                      present; latched, e.g. map_server or sigma_mcl)
//             obstacles                nav_msgs/OccupancyGrid (optional) live obstacle grid:
//                                      cells it sees free reject evidence
// Publishes   people_map               nav_msgs/OccupancyGrid 0-100 = 100 P_p, -1 where the map
//                                      rules people out (frame of the map), at ~publish_rate
//             people                   sigma_robot/PersonClusters (frame of the map): group
//                                      centres and weights, at ~publish_rate
// Uses tf <map frame> -> <image frame> at the image stamp (the map's z = 0 is the floor).
// Parameters (private, docs/perception.md): ~publish_rate (1.0 Hz) ~sync_tolerance (0.02 s)
//   ~skin_model ("": the face detector's defaults; else a face_train YAML)     read once
//   live-tunable (cfg/PeopleMap.cfg): ~skin_threshold 0.1 ~majority_window 7 ~pixel_step 2
//   ~min_range 0.5 ~max_range 5 ~min_height 0.5 ~max_height 2.1 ~decay_time 60 ~gain 0.3
//   ~saturation 4 ~smooth_sigma 0.2 ~cluster_threshold 0.2 ~merge_distance 1.5
// Bad input -> a throttled error naming the topic (no map yet, no camera_info, wrong encoding,
// no depth, no tf).
#include <memory>
#include <mutex>

#include <dynamic_reconfigure/server.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sigma_robot/PeopleMapConfig.h>
#include <sigma_robot/PersonClusters.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "perception/people_map.h"
#include "perception/ros/image_inputs.h"
#include "perception/ros/stamp_pairer.h"

namespace sigma_robot {

namespace sp = sigma::perception;

namespace {
sp::Grid fromMsg(const nav_msgs::OccupancyGrid& m) {
  sp::Grid g;
  g.width = static_cast<int>(m.info.width);
  g.height = static_cast<int>(m.info.height);
  g.resolution = m.info.resolution;
  g.origin_x = m.info.origin.position.x;
  g.origin_y = m.info.origin.position.y;
  g.cells.assign(m.data.begin(), m.data.end());
  return g;
}
}  // namespace

class PeopleMapNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    double rate, tol;
    pnh.param("publish_rate", rate, 1.0);
    pnh.param("sync_tolerance", tol, 0.02);
    std::string model;
    pnh.param<std::string>("skin_model", model, "");
    if (!model.empty()) skin_ = sp::loadSkinModel(model);  // throws naming the file
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<PeopleMapConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](PeopleMapConfig& c, uint32_t) { configure(c); });
    tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
    tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    pairer_ = std::make_unique<sp::StampPairer>(
        tol, [this](const sensor_msgs::ImageConstPtr& i, const sensor_msgs::ImageConstPtr& d) { process(*i, *d); },
        [this](const sensor_msgs::ImageConstPtr& i) {
          NODELET_ERROR_THROTTLE(5.0, "people_map: no depth on %s for the image at %.3f; skipping it",
                                 depth_sub_.getTopic().c_str(), i->header.stamp.toSec());
        });
    grid_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("people_map", 1, true);
    people_pub_ = nh.advertise<PersonClusters>("people", 5);
    map_sub_ = nh.subscribe<nav_msgs::OccupancyGrid>("map", 1, [this](const nav_msgs::OccupancyGridConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      try {
        map_frame_ = m->header.frame_id.empty() ? "map" : m->header.frame_id;
        map_info_ = m->info;
        map_ = std::make_unique<sp::PeopleMap>(fromMsg(*m), skin_, params_);
        NODELET_INFO("people_map: static map %ux%u at %.3f m in '%s'", m->info.width,
                     m->info.height, m->info.resolution, map_frame_.c_str());
      } catch (const std::exception& e) {
        NODELET_ERROR("people_map: %s: %s", map_sub_.getTopic().c_str(), e.what());
      }
    });
    live_sub_ = nh.subscribe<nav_msgs::OccupancyGrid>("obstacles", 1, [this](const nav_msgs::OccupancyGridConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      live_ = std::make_unique<sp::Grid>(fromMsg(*m));
    });
    info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>("stereo/left/camera_info", 2,
        [this](const sensor_msgs::CameraInfoConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          info_ = m;
        });
    image_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/left/image_color", 5,
        [this](const sensor_msgs::ImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          pairer_->addImage(m);
        });
    depth_sub_ = nh.subscribe<sensor_msgs::Image>("stereo/left/depth", 5,
        [this](const sensor_msgs::ImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          pairer_->addDepth(m);
        });
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / std::max(0.01, rate)),
                                [this](const ros::WallTimerEvent&) { publish(); });
  }

 private:
  void configure(const PeopleMapConfig& c) {
    sp::PeopleMapParams p;
    p.skin_threshold = c.skin_threshold;
    p.majority_window = c.majority_window | 1;
    p.pixel_step = c.pixel_step;
    p.min_range = c.min_range;
    p.max_range = c.max_range;
    p.min_height = c.min_height;
    p.max_height = c.max_height;
    p.decay_time = c.decay_time;
    p.gain = c.gain;
    p.saturation = c.saturation;
    p.smooth_sigma = c.smooth_sigma;
    p.cluster_threshold = c.cluster_threshold;
    p.merge_distance = c.merge_distance;
    std::lock_guard<std::mutex> lock(mutex_);
    params_ = p;
    if (map_) map_->setParams(p);  // (occupied_threshold / wall_margin apply to the next map)
  }

  void process(const sensor_msgs::Image& img, const sensor_msgs::Image& depth_msg) {
    if (!map_) {
      NODELET_WARN_THROTTLE(5.0, "people_map: no static map on %s yet; skipping images",
                            map_sub_.getTopic().c_str());
      return;
    }
    if (!info_) {
      NODELET_ERROR_THROTTLE(5.0, "people_map: no camera_info on %s yet; skipping images",
                             info_sub_.getTopic().c_str());
      return;
    }
    try {
      const sp::Intrinsics K = sp::intrinsicsFromInfo(*info_, info_sub_.getTopic());
      const cv::Mat bgr = sp::colorImage(img, image_sub_.getTopic());
      const cv::Mat depth = sp::depthImage(depth_msg, depth_sub_.getTopic());
      if (depth.size() != bgr.size())
        throw std::runtime_error(depth_sub_.getTopic() + ": depth size differs from the image on " +
                                 image_sub_.getTopic());
      Eigen::Isometry3d T;
      try {
        T = tf2::transformToEigen(tf_buffer_->lookupTransform(map_frame_, img.header.frame_id,
                                                              img.header.stamp, ros::Duration(0.1)));
      } catch (const tf2::TransformException& e) {
        throw std::runtime_error("no tf " + map_frame_ + " -> " + img.header.frame_id + ": " + e.what());
      }
      map_->update(img.header.stamp.toSec(), bgr, depth, K, T, live_.get());
      last_stamp_ = img.header.stamp;
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "people_map: %s", e.what());
    }
  }

  void publish() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!map_ || last_stamp_.isZero()) return;
    const sp::Grid g = map_->toGrid();
    nav_msgs::OccupancyGrid m;
    m.header.stamp = last_stamp_;
    m.header.frame_id = map_frame_;
    m.info = map_info_;
    m.info.map_load_time = last_stamp_;
    m.data.assign(g.cells.begin(), g.cells.end());
    grid_pub_.publish(m);
    PersonClusters pc;
    pc.header = m.header;
    for (const sp::PersonCluster& c : map_->clusters()) {
      geometry_msgs::Point p;
      p.x = c.position.x();
      p.y = c.position.y();
      pc.positions.push_back(p);
      pc.weights.push_back(static_cast<float>(c.weight));
    }
    people_pub_.publish(pc);
  }

  sp::SkinModel skin_;
  sp::PeopleMapParams params_;
  std::unique_ptr<sp::PeopleMap> map_;
  std::unique_ptr<sp::Grid> live_;
  nav_msgs::MapMetaData map_info_;
  std::string map_frame_ = "map";
  ros::Time last_stamp_;
  sensor_msgs::CameraInfoConstPtr info_;
  std::mutex mutex_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<PeopleMapConfig>> reconfigure_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  std::unique_ptr<sp::StampPairer> pairer_;
  ros::Publisher grid_pub_, people_pub_;
  ros::Subscriber map_sub_, live_sub_, info_sub_, image_sub_, depth_sub_;
  ros::WallTimer timer_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::PeopleMapNodelet, nodelet::Nodelet)
