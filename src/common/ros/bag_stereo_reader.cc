#include "common/ros/bag_stereo_reader.h"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <cv_bridge/cv_bridge.h>
#include <nav_msgs/Odometry.h>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "common/ros/conversions.h"

namespace sigma {
namespace {

struct TimedPose {
  double t;
  Eigen::Isometry3d T;
};

Eigen::Isometry3d poseFromMsg(const geometry_msgs::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  T.linear() = Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                  p.orientation.z)
                   .normalized()
                   .toRotationMatrix();
  return T;
}

Eigen::Isometry3d poseFromTransform(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  T.linear() =
      Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z)
          .normalized()
          .toRotationMatrix();
  return T;
}

// Linear interpolation of translation, slerp of rotation. Stamps outside the series by more
// than `slack` seconds give false; within the slack the nearest end is used.
bool interpolate(const std::vector<TimedPose>& s, double t, double slack, Eigen::Isometry3d* out) {
  if (s.empty()) return false;
  if (t <= s.front().t) {
    if (s.front().t - t > slack) return false;
    *out = s.front().T;
    return true;
  }
  if (t >= s.back().t) {
    if (t - s.back().t > slack) return false;
    *out = s.back().T;
    return true;
  }
  auto hi = std::lower_bound(s.begin(), s.end(), t,
                             [](const TimedPose& p, double x) { return p.t < x; });
  auto lo = hi - 1;
  const double a = (t - lo->t) / std::max(1e-12, hi->t - lo->t);
  const Eigen::Quaterniond q0(lo->T.linear()), q1(hi->T.linear());
  out->setIdentity();
  out->translation() = (1 - a) * lo->T.translation() + a * hi->T.translation();
  out->linear() = q0.slerp(a, q1).toRotationMatrix();
  return true;
}

cv::Mat toGrey(const sensor_msgs::Image& img, const std::string& where) {
  try {
    cv_bridge::CvImageConstPtr cv = cv_bridge::toCvCopy(img, "mono8");
    return cv->image;
  } catch (const cv_bridge::Exception& e) {
    throw std::runtime_error(where + ": cannot convert image with encoding '" + img.encoding +
                             "' to mono8: " + e.what());
  }
}

}  // namespace

struct BagStereoReader::Impl {
  std::string path;
  BagStereoTopics topics;
  rosbag::Bag bag;
  StereoCamera camera;
  sensor_msgs::CameraInfo left_info, right_info;
  std::string camera_frame, base_frame = "base_link";
  Eigen::Isometry3d base_to_camera = Eigen::Isometry3d::Identity();
  bool has_tf = false;
  std::unique_ptr<tf2::BufferCore> tf;
  struct Pair {
    double stamp;
    rosbag::MessageInstance left, right;
  };
  std::vector<Pair> pairs;
  size_t unpaired = 0;
  std::vector<TimedPose> odom, ground_truth;

  std::string where(const std::string& topic) const { return "bag " + path + ", topic " + topic; }

  // base_link -> camera at time t (falls back to the first-frame transform).
  Eigen::Isometry3d baseToCameraAt(double t) const {
    if (!has_tf) return base_to_camera;
    try {
      geometry_msgs::TransformStamped ts =
          tf->lookupTransform(base_frame, camera_frame, ros::Time(t));
      return poseFromTransform(ts.transform);
    } catch (const tf2::TransformException&) {
      return base_to_camera;
    }
  }
};

BagStereoReader::BagStereoReader(const std::string& bag_path, const BagStereoTopics& topics)
    : impl_(new Impl) {
  Impl& d = *impl_;
  d.path = bag_path;
  d.topics = topics;
  try {
    d.bag.open(bag_path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException& e) {
    throw std::runtime_error("cannot open bag " + bag_path + ": it has no index (" + e.what() +
                             "): the recording was cut short (killed rosbag record, full disk, "
                             "a copied .bag.active?); repair it with `rosbag reindex " +
                             bag_path + "` (keeps the original as *.orig.bag)");
  } catch (const rosbag::BagException& e) {
    if (!std::ifstream(bag_path))
      throw std::runtime_error("cannot open bag " + bag_path + ": no such readable file");
    throw std::runtime_error("cannot open bag " + bag_path + ": " + e.what() +
                             ": the file is truncated or corrupt (a recording cut short: killed "
                             "rosbag record, full disk, a copied .bag.active?); repair it with "
                             "`rosbag reindex " + bag_path + "` (keeps the original as "
                             "*.orig.bag)");
  }

  // Calibration: the first camera_info of each side.
  sensor_msgs::CameraInfo::ConstPtr info[2];
  const std::string info_topic[2] = {topics.left_info, topics.right_info};
  for (int side = 0; side < 2; ++side) {
    rosbag::View v(d.bag, rosbag::TopicQuery(info_topic[side]));
    for (const rosbag::MessageInstance& m : v) {
      info[side] = m.instantiate<sensor_msgs::CameraInfo>();
      if (info[side]) break;
    }
    if (!info[side]) {
      throw std::runtime_error(d.where(info_topic[side]) +
                               ": no sensor_msgs/CameraInfo message (no calibration)");
    }
  }
  try {
    d.camera = stereoCameraFromProjection(*info[0], *info[1]);  // raw or rectified
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("bag " + bag_path + ", topics " + info_topic[0] + " and " +
                             info_topic[1] + ": " + e.what());
  }
  d.camera_frame = info[0]->header.frame_id;
  d.left_info = *info[0];
  d.right_info = *info[1];

  // Images, paired by equal stamps.
  std::map<uint64_t, rosbag::MessageInstance> left, right;
  const std::string image_topic[2] = {topics.left_image, topics.right_image};
  for (int side = 0; side < 2; ++side) {
    rosbag::View v(d.bag, rosbag::TopicQuery(image_topic[side]));
    auto& dst = side == 0 ? left : right;
    for (const rosbag::MessageInstance& m : v) {
      sensor_msgs::Image::ConstPtr img = m.instantiate<sensor_msgs::Image>();
      if (!img) {
        throw std::runtime_error(d.where(image_topic[side]) + ": message of type " +
                                 m.getDataType() + ", expected sensor_msgs/Image");
      }
      if (d.camera_frame.empty() && side == 0) d.camera_frame = img->header.frame_id;
      dst.emplace(img->header.stamp.toNSec(), m);
    }
    if (dst.empty()) {
      throw std::runtime_error(d.where(image_topic[side]) + ": no images");
    }
  }
  for (const auto& l : left) {
    auto r = right.find(l.first);
    if (r == right.end()) {
      ++d.unpaired;
      continue;
    }
    d.pairs.push_back({ros::Time().fromNSec(l.first).toSec(), l.second, r->second});
  }
  d.unpaired += right.size() - d.pairs.size();
  if (d.pairs.empty()) {
    std::ostringstream s;
    s << "bag " << bag_path << ": no left/right image pairs with equal stamps on "
      << topics.left_image << " (" << left.size() << " images) and " << topics.right_image
      << " (" << right.size() << " images); the stereo images are not synchronized";
    throw std::runtime_error(s.str());
  }
  if (d.unpaired > 0) {
    std::cerr << "bag " << bag_path << ": " << d.unpaired
              << " images without a partner of equal stamp skipped (" << d.pairs.size()
              << " pairs)" << std::endl;
  }

  // Odometry and ground truth.
  const std::string pose_topic[2] = {topics.odom, topics.ground_truth};
  for (int k = 0; k < 2; ++k) {
    if (pose_topic[k].empty()) continue;
    rosbag::View v(d.bag, rosbag::TopicQuery(pose_topic[k]));
    auto& dst = k == 0 ? d.odom : d.ground_truth;
    for (const rosbag::MessageInstance& m : v) {
      nav_msgs::Odometry::ConstPtr o = m.instantiate<nav_msgs::Odometry>();
      if (!o) {
        throw std::runtime_error(d.where(pose_topic[k]) + ": message of type " +
                                 m.getDataType() + ", expected nav_msgs/Odometry");
      }
      if (k == 0 && !o->child_frame_id.empty()) d.base_frame = o->child_frame_id;
      dst.push_back({o->header.stamp.toSec(), poseFromMsg(o->pose.pose)});
    }
    std::stable_sort(dst.begin(), dst.end(),
                     [](const TimedPose& a, const TimedPose& b) { return a.t < b.t; });
  }

  // TF: static and dynamic transforms into one buffer spanning the whole bag.
  const double span = (d.bag.getSize() > 0)
                          ? (rosbag::View(d.bag).getEndTime() - rosbag::View(d.bag).getBeginTime())
                                .toSec()
                          : 0.0;
  d.tf.reset(new tf2::BufferCore(ros::Duration(span + 60.0)));
  rosbag::View tfv(d.bag, rosbag::TopicQuery(std::vector<std::string>{"/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : tfv) {
    tf2_msgs::TFMessage::ConstPtr tfm = m.instantiate<tf2_msgs::TFMessage>();
    if (!tfm) continue;
    const bool is_static = m.getTopic() == "/tf_static";
    for (const auto& t : tfm->transforms) d.tf->setTransform(t, "bag", is_static);
  }
  if (!d.camera_frame.empty()) {
    try {
      geometry_msgs::TransformStamped ts = d.tf->lookupTransform(
          d.base_frame, d.camera_frame, ros::Time(d.pairs.front().stamp));
      d.base_to_camera = poseFromTransform(ts.transform);
      d.has_tf = true;
    } catch (const tf2::TransformException& e) {
      try {  // the latest transform, e.g. when /tf starts after the first image
        geometry_msgs::TransformStamped ts =
            d.tf->lookupTransform(d.base_frame, d.camera_frame, ros::Time(0));
        d.base_to_camera = poseFromTransform(ts.transform);
        d.has_tf = true;
      } catch (const tf2::TransformException& e2) {
        std::cerr << "bag " << bag_path << ": no transform " << d.base_frame << " -> "
                  << d.camera_frame << " on /tf_static or /tf (" << e2.what()
                  << "); using identity" << std::endl;
      }
    }
  } else {
    std::cerr << "bag " << bag_path
              << ": camera_info and images have no frame_id; base -> camera is identity"
              << std::endl;
  }
}

BagStereoReader::~BagStereoReader() = default;

const StereoCamera& BagStereoReader::camera() const { return impl_->camera; }
const sensor_msgs::CameraInfo& BagStereoReader::leftInfo() const { return impl_->left_info; }
const sensor_msgs::CameraInfo& BagStereoReader::rightInfo() const { return impl_->right_info; }
const Eigen::Isometry3d& BagStereoReader::baseToCamera() const { return impl_->base_to_camera; }
size_t BagStereoReader::size() const { return impl_->pairs.size(); }
size_t BagStereoReader::unpairedImages() const { return impl_->unpaired; }

BagStereoPair BagStereoReader::pair(size_t i) const {
  const Impl& d = *impl_;
  if (i >= d.pairs.size()) {
    throw std::out_of_range("bag " + d.path + ": pair " + std::to_string(i) + " of " +
                            std::to_string(d.pairs.size()));
  }
  const Impl::Pair& p = d.pairs[i];
  BagStereoPair out;
  out.stamp = p.stamp;
  try {
    out.left = toGrey(*p.left.instantiate<sensor_msgs::Image>(), d.where(d.topics.left_image));
    out.right = toGrey(*p.right.instantiate<sensor_msgs::Image>(), d.where(d.topics.right_image));
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error("bag " + d.path + ": cannot read pair " + std::to_string(i) +
                             " (" + e.what() + "): the file is truncated or corrupt; try "
                             "`rosbag reindex " + d.path + "`");
  }
  if (out.left.cols != d.camera.width || out.left.rows != d.camera.height ||
      out.right.size() != out.left.size()) {
    std::ostringstream s;
    s << "bag " << d.path << ": pair " << i << " at t=" << p.stamp << " has images "
      << out.left.cols << "x" << out.left.rows << " / " << out.right.cols << "x"
      << out.right.rows << " but camera_info says " << d.camera.width << "x"
      << d.camera.height;
    throw std::runtime_error(s.str());
  }
  out.has_odom = interpolate(d.odom, p.stamp, 0.05, &out.odom_base);
  return out;
}

std::vector<StampedPose> BagStereoReader::groundTruthCamera() const {
  const Impl& d = *impl_;
  std::vector<StampedPose> out;
  for (const Impl::Pair& p : d.pairs) {
    Eigen::Isometry3d world_base;
    if (!interpolate(d.ground_truth, p.stamp, 0.05, &world_base)) continue;
    out.push_back({p.stamp, world_base * d.baseToCameraAt(p.stamp)});
  }
  return out;
}

}  // namespace sigma
