// face_detector nodelet (sigma_robot/FaceDetectorNodelet): thin bridge between a colour
// camera with registered depth and sigma::perception::FaceDetector (skin, Appendix A) or
// CascadeFaceDetector (OpenCV Haar/LBP).
//
// Subscribes  stereo/left/image_color  sensor_msgs/Image bgr8 or rgb8 (remap for your camera)
//             stereo/left/depth        sensor_msgs/Image 32FC1 [m] or 16UC1 [mm], registered
//                                      to the colour image, same stamps (+- ~sync_tolerance)
//             stereo/left/camera_info  sensor_msgs/CameraInfo of the colour image (P or K)
// Publishes   faces                    sigma_robot/FaceDetections (header = the image's; boxes,
//                                      positions in its optical frame, scores; best first)
//             ~debug_image             sensor_msgs/Image bgr8: skin mask in magenta, candidate
//                                      boxes grey, faces green (only when subscribed)
// Parameters (private, docs/perception.md):
//   ~method ("skin")  skin | cascade                                  read once
//   ~skin_model ("")  YAML of the skin model (face_train output); overrides ~h_mean.. read once
//   ~cascade_file (/usr/share/opencv4/haarcascades/haarcascade_frontalface_default.xml)
//   ~max_faces (0 = all) ~sync_tolerance (0.02 s)                     read once
//   ~floor_frame ("base_link")  z-up frame with z = 0 on the floor; when tf has it -> the
//                    image frame, the height prior N(~height_mean, ~height_sigma) applies ("" = off)
//   live-tunable (cfg/FaceDetector.cfg): ~h_mean 11 ~h_sigma 3 ~s_mean 0.5 ~s_sigma 0.1
//   ~v_mean 0.5 ~v_sigma 0.2 ~skin_threshold 0.1 ~majority_window 7 ~min_area 49
//   ~face_width 0.11 ~face_height 0.15 ~area_ratio 0.8 ~area_sigma 0.5 ~depth_mean 2
//   ~depth_sigma 1.0 ~height_mean 1.55 ~height_sigma 0.3
//   ~min_score 0.5 ~depth_trim 0 ~split_area_ratio 1.6 ~head_rows_ratio 1.1 ~min_depth 0.2 ~max_depth 10 ~cascade_scale_factor 1.1
//   ~cascade_min_neighbors 3 ~cascade_min_size 12
// Bad input (wrong encoding, no depth for the images, no camera_info) -> a throttled error
// naming the topic; the frame is skipped.
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sigma_robot/FaceDetections.h>
#include <sigma_robot/FaceDetectorConfig.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "perception/cascade_face_detector.h"
#include "perception/face_detector.h"
#include "perception/ros/image_inputs.h"
#include "perception/ros/stamp_pairer.h"

namespace sigma_robot {

namespace sp = sigma::perception;

class FaceDetectorNodelet : public nodelet::Nodelet {
 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("method", method_, "skin");
    if (method_ != "skin" && method_ != "cascade") {
      NODELET_FATAL("face_detector: ~method must be 'skin' or 'cascade', got '%s'", method_.c_str());
      throw std::runtime_error("face_detector: bad ~method '" + method_ + "'");
    }
    std::string model_file;
    pnh.param<std::string>("skin_model", model_file, "");
    if (!model_file.empty()) {
      const sp::SkinModel m = sp::loadSkinModel(model_file);  // throws naming the file
      pnh.setParam("h_mean", m.h_mean);
      pnh.setParam("h_sigma", m.h_sigma);
      pnh.setParam("s_mean", m.s_mean);
      pnh.setParam("s_sigma", m.s_sigma);
      pnh.setParam("v_mean", m.v_mean);
      pnh.setParam("v_sigma", m.v_sigma);
      NODELET_INFO("face_detector: skin model from %s (H %.1f +- %.1f deg)", model_file.c_str(),
                   m.h_mean, m.h_sigma);
    }
    pnh.param<std::string>("cascade_file", cascade_.file, cascade_.file);
    pnh.param("max_faces", max_faces_, 0);
    pnh.param("sync_tolerance", sync_tolerance_, 0.02);
    pnh.param<std::string>("floor_frame", floor_frame_, "base_link");
    if (!floor_frame_.empty()) {
      tf_buffer_ = std::make_unique<tf2_ros::Buffer>();
      tf_listener_ = std::make_unique<tf2_ros::TransformListener>(*tf_buffer_);
    }
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<FaceDetectorConfig>>(
        reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](FaceDetectorConfig& c, uint32_t) { configure(c); });
    if (method_ == "cascade" && !cascade_det_)
      throw std::runtime_error("face_detector: cannot load the cascade ~cascade_file '" +
                               cascade_.file + "'");

    pairer_ = std::make_unique<sp::StampPairer>(
        sync_tolerance_,
        [this](const sensor_msgs::ImageConstPtr& i, const sensor_msgs::ImageConstPtr& d) { process(*i, *d); },
        [this](const sensor_msgs::ImageConstPtr& i) {
          NODELET_ERROR_THROTTLE(5.0, "face_detector: no depth on %s for the image at %.3f on "
                                 "%s; skipping it", depth_sub_.getTopic().c_str(),
                                 i->header.stamp.toSec(), image_sub_.getTopic().c_str());
        });
    faces_pub_ = nh.advertise<FaceDetections>("faces", 10);
    debug_pub_ = pnh.advertise<sensor_msgs::Image>("debug_image", 2);
    info_sub_ = nh.subscribe<sensor_msgs::CameraInfo>(
        "stereo/left/camera_info", 2, [this](const sensor_msgs::CameraInfoConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          info_ = m;
        });
    image_sub_ = nh.subscribe<sensor_msgs::Image>(
        "stereo/left/image_color", 5, [this](const sensor_msgs::ImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          pairer_->addImage(m);
        });
    depth_sub_ = nh.subscribe<sensor_msgs::Image>(
        "stereo/left/depth", 5, [this](const sensor_msgs::ImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          pairer_->addDepth(m);
        });
    NODELET_INFO("face_detector: method %s; %s + %s + %s -> %s", method_.c_str(),
                 image_sub_.getTopic().c_str(), depth_sub_.getTopic().c_str(),
                 info_sub_.getTopic().c_str(), faces_pub_.getTopic().c_str());
  }

 private:
  void configure(const FaceDetectorConfig& c) {
    sp::FaceDetectorParams p;
    p.skin.h_mean = c.h_mean;
    p.skin.h_sigma = c.h_sigma;
    p.skin.s_mean = c.s_mean;
    p.skin.s_sigma = c.s_sigma;
    p.skin.v_mean = c.v_mean;
    p.skin.v_sigma = c.v_sigma;
    p.skin_threshold = c.skin_threshold;
    p.majority_window = c.majority_window | 1;
    p.min_area = c.min_area;
    p.face_width = c.face_width;
    p.face_height = c.face_height;
    p.area_ratio = c.area_ratio;
    p.area_sigma = c.area_sigma;
    p.height_mean = c.height_mean;
    p.height_sigma = c.height_sigma;
    p.depth_mean = c.depth_mean;
    p.depth_sigma = c.depth_sigma;
    p.min_score = c.min_score;
    p.min_depth = c.min_depth;
    p.depth_trim = c.depth_trim;
    p.split_area_ratio = c.split_area_ratio;
    p.head_rows_ratio = c.head_rows_ratio;
    p.max_depth = std::max(c.max_depth, c.min_depth + 0.01);
    sp::CascadeParams cp = cascade_;
    cp.scale_factor = c.cascade_scale_factor;
    cp.min_neighbors = c.cascade_min_neighbors;
    cp.min_size = c.cascade_min_size;
    std::lock_guard<std::mutex> lock(mutex_);
    try {
      skin_.setParams(p);
      if (method_ == "cascade" && (!cascade_det_ || cp.scale_factor != cascade_.scale_factor ||
                                   cp.min_neighbors != cascade_.min_neighbors ||
                                   cp.min_size != cascade_.min_size)) {
        cascade_det_ = std::make_unique<sp::CascadeFaceDetector>(cp);  // throws naming the file
        cascade_ = cp;
      }
    } catch (const std::exception& e) {
      NODELET_ERROR("face_detector: parameters not applied: %s", e.what());
    }
  }

  void process(const sensor_msgs::Image& img, const sensor_msgs::Image& depth_msg) {
    if (!info_) {
      NODELET_ERROR_THROTTLE(5.0, "face_detector: no camera_info on %s yet; skipping images",
                             info_sub_.getTopic().c_str());
      return;
    }
    cv::Mat bgr, depth;
    sp::Intrinsics K;
    try {
      K = sp::intrinsicsFromInfo(*info_, info_sub_.getTopic());
      bgr = sp::colorImage(img, image_sub_.getTopic());
      depth = sp::depthImage(depth_msg, depth_sub_.getTopic());
      if (depth.size() != bgr.size())
        throw std::runtime_error(depth_sub_.getTopic() + ": depth is " +
                                 std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                                 ", the image on " + image_sub_.getTopic() + " is " +
                                 std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows));
    } catch (const std::exception& e) {
      NODELET_ERROR_THROTTLE(5.0, "face_detector: %s", e.what());
      return;
    }
    Eigen::Isometry3d T_floor_cam;
    bool have_pose = false;
    if (tf_buffer_) {
      try {
        T_floor_cam = tf2::transformToEigen(tf_buffer_->lookupTransform(
            floor_frame_, img.header.frame_id, img.header.stamp, ros::Duration(0.05)));
        have_pose = true;
      } catch (const tf2::TransformException& e) {
        NODELET_WARN_THROTTLE(10.0, "face_detector: no tf %s -> %s (%s); no height prior",
                              floor_frame_.c_str(), img.header.frame_id.c_str(), e.what());
      }
    }
    const bool debug = debug_pub_.getNumSubscribers() > 0;
    sp::FaceDetectorDebug dbg;
    std::vector<sp::FaceCandidate> faces;
    if (method_ == "skin") {
      faces = skin_.detect(bgr, depth, K, debug ? &dbg : nullptr, have_pose ? &T_floor_cam : nullptr);
    } else {
      faces = cascade_det_->detect(bgr, depth, K);
      dbg.candidates = faces;
    }
    if (max_faces_ > 0 && static_cast<int>(faces.size()) > max_faces_) faces.resize(max_faces_);
    FaceDetections out;
    out.header = img.header;
    for (const sp::FaceCandidate& c : faces) {
      FaceDetection f;
      f.box.x_offset = c.box.x;
      f.box.y_offset = c.box.y;
      f.box.width = c.box.width;
      f.box.height = c.box.height;
      f.position.x = c.position.x();
      f.position.y = c.position.y();
      f.position.z = c.position.z();
      f.score = static_cast<float>(c.score);
      out.faces.push_back(f);
    }
    faces_pub_.publish(out);
    if (debug)
      debug_pub_.publish(cv_bridge::CvImage(img.header, "bgr8", sp::drawFaces(bgr, dbg, faces))
                             .toImageMsg());
  }

  std::string method_, floor_frame_;
  std::unique_ptr<tf2_ros::Buffer> tf_buffer_;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener_;
  int max_faces_ = 0;
  double sync_tolerance_ = 0.02;
  sp::FaceDetector skin_;
  sp::CascadeParams cascade_;
  std::unique_ptr<sp::CascadeFaceDetector> cascade_det_;
  std::mutex mutex_;
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<FaceDetectorConfig>> reconfigure_;
  sensor_msgs::CameraInfoConstPtr info_;
  std::unique_ptr<sp::StampPairer> pairer_;
  ros::Publisher faces_pub_, debug_pub_;
  ros::Subscriber info_sub_, image_sub_, depth_sub_;
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::FaceDetectorNodelet, nodelet::Nodelet)
