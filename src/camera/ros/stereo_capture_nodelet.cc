// sigma_robot/StereoCaptureNodelet: publishes synchronized stereo pairs (identical stamps on
// both images and both camera_infos) from a folder of image pairs (camera/stereo_sequence.h)
// or from V4L2 devices (camera/stereo_device.h). A thin bridge: discovery, reading and checks
// live in the ROS-free core; this file only wires parameters, calibration and publishers.
//
// Published (relative to the node's namespace):
//   stereo/left/image_raw, stereo/right/image_raw   sensor_msgs/Image (image_transport)
//   stereo/left/camera_info, stereo/right/camera_info  sensor_msgs/CameraInfo
// Services: ~left/set_camera_info, ~right/set_camera_info (camera_info_manager).
//
// Parameters (private, default):
//   ~folder ("")            image folder (left/ + right/, KITTI, EuRoC); empty = use devices
//   ~device_left ("/dev/video0"), ~device_right ("/dev/video1")  V4L2 devices (or "N")
//   ~side_by_side (false)   one device (~device_left) whose frames are left|right halves
//   ~width, ~height (0)     requested device frame size (0 = driver default)
//   ~device_fps (0)         requested device frame rate (0 = driver default)
//   ~left_camera_info_url, ~right_camera_info_url ("")  calibration YAML URLs (required;
//                           file:///abs/path.yaml or package://pkg/path.yaml; a bare absolute
//                           path is taken as file://)
//   ~left_camera_name ("left"), ~right_camera_name ("right")  camera_info_manager names
//   ~left_frame_id ("camera_left_optical_frame"), ~right_frame_id ("camera_right_optical_frame")
//   ~rate (15.0)            publish rate [Hz]; <= 0: folders as fast as possible while anyone
//                           subscribes (publisher queues of 100 pairs), devices at every frame the device delivers (with a
//                           device, a rate below the device's drops frames)
//   ~loop (false)           restart the folder sequence at its end
//   ~file_stamps (false)    stamp with the folder's times (times.txt / EuRoC) instead of now
//   ~mono (true)            publish mono8 (else bgr8)
//   ~wait_for_subscribers (false)  folders: start only once both images and both
//                           camera_infos have a subscriber (so none of the sequence is lost)
//   ~rectify (true)         calibrations with distortion / rectification rotation: publish
//                           rectified images and the rectified camera_info (D = 0, R = I,
//                           K = P); false: publish the raw images with the raw camera_info
//   ~exit_on_error (false)  request shutdown of the process after a fatal error
// Calibrations are read once at start-up (set_camera_info writes the YAML for the next start).
#include <atomic>
#include <memory>
#include <stdexcept>
#include <thread>

#include <camera_info_manager/camera_info_manager.h>
#include <cv_bridge/cv_bridge.h>
#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>

#include <boost/filesystem.hpp>

#include "camera/stereo_device.h"
#include "camera/stereo_rectifier.h"
#include "camera/stereo_sequence.h"
#include "common/ros/conversions.h"

namespace sigma_robot {
namespace {

sigma::CameraCalibration calibrationFromInfo(const sensor_msgs::CameraInfo& info) {
  sigma::CameraCalibration c;
  c.width = static_cast<int>(info.width);
  c.height = static_cast<int>(info.height);
  for (int i = 0; i < 9; ++i) {
    c.K(i / 3, i % 3) = info.K[i];
    c.R(i / 3, i % 3) = info.R[i];
  }
  for (int i = 0; i < 12; ++i) c.P(i / 4, i % 4) = info.P[i];
  c.D = info.D;
  return c;
}

void infoFromCalibration(const sigma::CameraCalibration& c, sensor_msgs::CameraInfo* info) {
  info->width = c.width;
  info->height = c.height;
  for (int i = 0; i < 9; ++i) {
    info->K[i] = c.K(i / 3, i % 3);
    info->R[i] = c.R(i / 3, i % 3);
  }
  for (int i = 0; i < 12; ++i) info->P[i] = c.P(i / 4, i % 4);
  info->D = c.D;
  info->distortion_model = "plumb_bob";
}

sensor_msgs::CameraInfo infoFromCalibrationCopy(const sigma::CameraCalibration& c) {
  sensor_msgs::CameraInfo info;
  infoFromCalibration(c, &info);
  return info;
}

}  // namespace

class StereoCaptureNodelet : public nodelet::Nodelet {
 public:
  ~StereoCaptureNodelet() override {
    stop_ = true;
    if (worker_.joinable()) worker_.join();
  }

 private:
  void onInit() override;
  void setup();  // throws std::runtime_error with the message to log
  void loadCalibration(const std::string& param, const std::string& name,
                       std::unique_ptr<camera_info_manager::CameraInfoManager>* cim,
                       std::string* url);
  void fail(const std::string& what);
  void runFolder();
  void runDevice();
  void publish(const cv::Mat& left, const cv::Mat& right, const ros::Time& stamp);
  bool allSubscribed() const {
    return left_pub_.getNumSubscribers() > 0 && right_pub_.getNumSubscribers() > 0 &&
           left_info_pub_.getNumSubscribers() > 0 && right_info_pub_.getNumSubscribers() > 0;
  }
  bool anySubscribed() const {
    return left_pub_.getNumSubscribers() + right_pub_.getNumSubscribers() +
               left_info_pub_.getNumSubscribers() + right_info_pub_.getNumSubscribers() >
           0;
  }

  // Parameters.
  std::string folder_, left_frame_, right_frame_;
  double rate_ = 15.0;
  bool loop_ = false, file_stamps_ = false, mono_ = true, wait_ = false, exit_on_error_ = false;
  bool rectify_ = true;
  sigma::StereoDeviceConfig device_config_;

  std::unique_ptr<sigma::StereoSequence> sequence_;
  std::unique_ptr<sigma::StereoDevice> device_;
  std::unique_ptr<camera_info_manager::CameraInfoManager> left_cim_, right_cim_;
  std::string left_url_, right_url_;
  sensor_msgs::CameraInfo left_info_, right_info_;  // what is published
  std::unique_ptr<sigma::StereoRectifier> rectifier_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::Publisher left_pub_, right_pub_;
  ros::Publisher left_info_pub_, right_info_pub_;
  cv::Mat first_left_, first_right_;  // the frame read while checking sizes (devices)
  std::thread worker_;
  std::atomic<bool> stop_{false};
};

void StereoCaptureNodelet::onInit() {
  try {
    setup();
  } catch (const std::exception& e) {
    fail(e.what());
    return;
  }
  worker_ = std::thread([this] {
    try {
      if (sequence_) runFolder();
      else runDevice();
    } catch (const std::exception& e) {
      fail(e.what());
    }
  });
}

void StereoCaptureNodelet::fail(const std::string& what) {
  NODELET_FATAL("stereo capture: %s; not publishing", what.c_str());
  if (exit_on_error_) ros::requestShutdown();
}

void StereoCaptureNodelet::loadCalibration(
    const std::string& param, const std::string& name,
    std::unique_ptr<camera_info_manager::CameraInfoManager>* cim, std::string* url) {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.param<std::string>(param, *url, "");
  if (url->empty()) {
    throw std::runtime_error("~" + param + " is not set: a calibration YAML is required "
                             "(file:///path/left.yaml or package://sigma_robot/...)");
  }
  if (!url->empty() && (*url)[0] == '/') *url = "file://" + *url;
  const std::string file_prefix = "file://";
  if (url->compare(0, file_prefix.size(), file_prefix) == 0) {
    const std::string path = url->substr(file_prefix.size());
    if (!boost::filesystem::is_regular_file(path)) {
      throw std::runtime_error("calibration file " + path + " (~" + param + ") does not exist");
    }
  }
  std::string cname;
  pnh.param<std::string>(name, cname, param.substr(0, param.find('_')));
  cim->reset(new camera_info_manager::CameraInfoManager(
      ros::NodeHandle(pnh, param.substr(0, param.find('_'))), cname));
  if (!(*cim)->validateURL(*url)) {
    throw std::runtime_error("calibration URL " + *url + " (~" + param + ") is not valid");
  }
  if (!(*cim)->loadCameraInfo(*url) || !(*cim)->isCalibrated()) {
    throw std::runtime_error("cannot load calibration " + *url + " (~" + param +
                             "): not a camera_info YAML");
  }
}

void StereoCaptureNodelet::setup() {
  ros::NodeHandle& pnh = getPrivateNodeHandle();
  pnh.param<std::string>("folder", folder_, "");
  pnh.param<std::string>("device_left", device_config_.left, "/dev/video0");
  pnh.param<std::string>("device_right", device_config_.right, "/dev/video1");
  pnh.param("side_by_side", device_config_.side_by_side, false);
  pnh.param("width", device_config_.width, 0);
  pnh.param("height", device_config_.height, 0);
  pnh.param("device_fps", device_config_.fps, 0.0);
  pnh.param<std::string>("left_frame_id", left_frame_, "camera_left_optical_frame");
  pnh.param<std::string>("right_frame_id", right_frame_, "camera_right_optical_frame");
  pnh.param("rate", rate_, 15.0);
  pnh.param("loop", loop_, false);
  pnh.param("file_stamps", file_stamps_, false);
  pnh.param("mono", mono_, true);
  pnh.param("wait_for_subscribers", wait_, false);
  pnh.param("exit_on_error", exit_on_error_, false);
  pnh.param("rectify", rectify_, true);

  // Calibration: both present, loadable, rectified and consistent.
  loadCalibration("left_camera_info_url", "left_camera_name", &left_cim_, &left_url_);
  loadCalibration("right_camera_info_url", "right_camera_name", &right_cim_, &right_url_);
  const sensor_msgs::CameraInfo li = left_cim_->getCameraInfo(), ri = right_cim_->getCameraInfo();
  const sigma::CameraCalibration lc = calibrationFromInfo(li), rc = calibrationFromInfo(ri);
  left_info_ = li;
  right_info_ = ri;
  if (!lc.isRectified() || !rc.isRectified()) {
    if (lc.width != rc.width || lc.height != rc.height) {
      throw std::runtime_error("calibrations " + left_url_ + " and " + right_url_ +
                               " are for different image sizes");
    }
    if (rectify_) {
      rectifier_.reset(new sigma::StereoRectifier(lc, rc));
      infoFromCalibration(lc.rectified(), &left_info_);
      infoFromCalibration(rc.rectified(), &right_info_);
      NODELET_INFO("stereo capture: calibrations have distortion/rotation; publishing rectified "
                   "images");
    } else {
      NODELET_WARN("stereo capture: ~rectify is false; publishing raw images with the raw "
                   "(distorted) calibration");
    }
  }
  try {  // the rectified geometry (P matrices) must be one stereo camera
    sigma::stereoCameraFromInfo(infoFromCalibrationCopy(calibrationFromInfo(left_info_).rectified()),
                                infoFromCalibrationCopy(calibrationFromInfo(right_info_).rectified()));
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("calibrations " + left_url_ + " and " + right_url_ + ": " + e.what());
  }

  // Source, and the size of its first pair against the calibration.
  std::string source;
  if (!folder_.empty()) {
    sequence_.reset(new sigma::StereoSequence(folder_));
    sequence_->read(0, mono_, &first_left_, &first_right_);
    source = sequence_->item(0).left;
    NODELET_INFO("stereo capture: %zu pairs (%s layout%s) from %s", sequence_->size(),
                 sequence_->layout().c_str(), sequence_->hasTimes() ? ", with times" : "",
                 folder_.c_str());
  } else {
    device_.reset(new sigma::StereoDevice(device_config_));
    device_->read(mono_, &first_left_, &first_right_);
    source = device_->describe();
    NODELET_INFO("stereo capture: %dx%d pairs from %s", first_left_.cols, first_left_.rows,
                 source.c_str());
  }
  if (first_left_.cols != static_cast<int>(li.width) ||
      first_left_.rows != static_cast<int>(li.height)) {
    throw std::runtime_error("calibration " + left_url_ + " is for " + std::to_string(li.width) +
                             "x" + std::to_string(li.height) + " images but " + source +
                             " is " + std::to_string(first_left_.cols) + "x" +
                             std::to_string(first_left_.rows));
  }

  ros::NodeHandle& nh = getNodeHandle();
  it_.reset(new image_transport::ImageTransport(nh));
  // Fixed rates: a short queue (live data, drop stale frames). As fast as possible: bursts of
  // up to 100 pairs are queued per subscriber instead of being dropped.
  const int queue = (sequence_ && rate_ <= 0) ? 100 : 2;
  left_pub_ = it_->advertise("stereo/left/image_raw", queue);
  right_pub_ = it_->advertise("stereo/right/image_raw", queue);
  left_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/left/camera_info", queue);
  right_info_pub_ = nh.advertise<sensor_msgs::CameraInfo>("stereo/right/camera_info", queue);
}

void StereoCaptureNodelet::publish(const cv::Mat& left, const cv::Mat& right,
                                   const ros::Time& stamp) {
  const char* enc = mono_ ? "mono8" : "bgr8";
  std_msgs::Header hl, hr;
  hl.stamp = hr.stamp = stamp;
  hl.frame_id = left_frame_;
  hr.frame_id = right_frame_;
  sensor_msgs::CameraInfo li = left_info_, ri = right_info_;
  li.header = hl;
  ri.header = hr;
  cv::Mat l = left, r = right;
  if (rectifier_) rectifier_->rectify(left, right, &l, &r);
  left_pub_.publish(cv_bridge::CvImage(hl, enc, l).toImageMsg());
  right_pub_.publish(cv_bridge::CvImage(hr, enc, r).toImageMsg());
  left_info_pub_.publish(li);
  right_info_pub_.publish(ri);
}

void StereoCaptureNodelet::runFolder() {
  const sigma::StereoSequence& seq = *sequence_;
  if (wait_) {
    while (!stop_ && ros::ok() && !allSubscribed()) ros::WallDuration(0.01).sleep();
  }
  const double period = rate_ > 0 ? 1.0 / rate_ : 1.0 / 15.0;
  const double span = seq.item(seq.size() - 1).time - seq.item(0).time + period;
  ros::Rate rate(rate_ > 0 ? rate_ : 1000.0);
  size_t published = 0;
  for (size_t pass = 0; !stop_ && ros::ok(); ++pass) {
    for (size_t i = 0; i < seq.size() && !stop_ && ros::ok(); ++i) {
      if (rate_ <= 0) {
        while (!stop_ && ros::ok() && !anySubscribed()) ros::WallDuration(0.01).sleep();
      }
      cv::Mat l, r;
      if (pass == 0 && i == 0) {
        l = first_left_;
        r = first_right_;
      } else {
        try {
          seq.read(i, mono_, &l, &r);
        } catch (const std::runtime_error& e) {
          NODELET_ERROR("stereo capture: %s; pair %zu skipped", e.what(), i);
          continue;
        }
        if (l.size() != first_left_.size()) {
          NODELET_ERROR("stereo capture: %s is %dx%d, the calibration is for %dx%d; pair skipped",
                        seq.item(i).left.c_str(), l.cols, l.rows, first_left_.cols,
                        first_left_.rows);
          continue;
        }
      }
      const ros::Time stamp =
          file_stamps_ ? ros::Time(seq.item(i).time + pass * span) : ros::Time::now();
      publish(l, r, stamp);
      ++published;
      if (rate_ > 0) rate.sleep();
    }
    if (!loop_) break;
  }
  NODELET_INFO("stereo capture: published %zu pairs from %s", published, folder_.c_str());
}

void StereoCaptureNodelet::runDevice() {
  ros::Time last = ros::Time::now();
  publish(first_left_, first_right_, last);
  int failures = 0;
  while (!stop_ && ros::ok()) {
    cv::Mat l, r;
    try {
      device_->read(mono_, &l, &r);
      failures = 0;
    } catch (const std::runtime_error& e) {
      if (++failures >= 50) throw std::runtime_error(std::string(e.what()) + " (50 times in a row)");
      NODELET_ERROR_THROTTLE(1.0, "stereo capture: %s", e.what());
      ros::WallDuration(0.02).sleep();
      continue;
    }
    const ros::Time stamp = ros::Time::now();
    if (l.size() != first_left_.size()) {
      NODELET_ERROR_THROTTLE(1.0, "stereo capture: %s delivers %dx%d, the calibration is for "
                             "%dx%d; frame dropped", device_->describe().c_str(), l.cols, l.rows,
                             first_left_.cols, first_left_.rows);
      continue;
    }
    // The device sets the pace; ~rate only drops frames (sleeping would queue stale frames).
    if (rate_ > 0 && (stamp - last).toSec() < 0.95 / rate_) continue;
    last = stamp;
    if (anySubscribed()) publish(l, r, stamp);
  }
}

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::StereoCaptureNodelet, nodelet::Nodelet)
