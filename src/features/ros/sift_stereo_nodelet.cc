// sift_stereo nodelet (sigma_robot/SiftStereoNodelet): thin bridge between the synchronized
// stereo pair and sigma::SiftStereoMatcher.
//
// Subscribes  stereo/left/image_raw, stereo/right/image_raw (mono8/bgr8, via image_transport),
//             stereo/left/camera_info, stereo/right/camera_info
// Publishes   stereo/features        (sigma_robot/StereoFeatures, frame = left camera_info's)
//             stereo/features_image  (bgr8, left|right (rectified) with the matches drawn; only
//                                     computed when someone subscribes)
// Rectified or raw images: with ~rectified "auto" the camera_info pair decides
// (features/ros/camera_info_calibration.h): D zero, R identity, K = P, shared P intrinsics and
// right P[3] = -fx * B -> the images are rectified and matched row by row; otherwise they are
// raw (distorted, unrectified) images of a calibrated pair as camera_calibration writes it
// (K, D plumb_bob / rational_polynomial, R = rectification rotation, P = rectified
// projection) and are matched with the epipolar constraint of that calibration
// (SiftStereoMatcher::matchUnrectified). In both cases the feature pixels are rectified pixels
// in the geometry of the camera_info's own R and P (image_geometry's convention; not a
// re-computed rectification) and the 3D points and covariances are in the left camera_info's
// frame (the raw left optical frame; features/ros/stereo_info_geometry.h). The rectification is rebuilt only when a camera_info changes. Unusable camera_info
// (e.g. an unsupported distortion_model) gives a throttled error and nothing is published.
// Parameters (private; the matcher ones are also in cfg/SiftStereo.cfg, dynamic_reconfigure):
//   ~rectified (string, "auto")      "auto": decide from camera_info; "true": the images are
//                                    rectified (only P is used, D/R ignored, e.g. image_rect
//                                    with the raw camera_info); "false": always rectify with
//                                    K, D, R, P
//   ~approximate_sync (bool, false)  ApproximateTime instead of ExactTime synchronization
//   ~queue_size (int, 10)            synchronizer queue per topic
//   ~sync_warn_period (double, 5.0)  [s] warn when inputs arrive but no synchronized set does
//   ~max_keypoints ... ~disparity_sigma: see cfg/SiftStereo.cfg / sift_stereo_matcher.h
#include <atomic>
#include <cmath>
#include <string>
#include <boost/bind/bind.hpp>
#include <memory>
#include <mutex>

#include <cv_bridge/cv_bridge.h>
#include <dynamic_reconfigure/server.h>
#include <image_transport/image_transport.h>
#include <image_transport/subscriber_filter.h>
#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/sync_policies/exact_time.h>
#include <message_filters/synchronizer.h>
#include <nodelet/nodelet.h>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sigma_robot/SiftStereoConfig.h>
#include <sigma_robot/StereoFeatures.h>

#include "common/ros/conversions.h"
#include "common/ros/reconfigure_bounds.h"
#include "features/ros/camera_info_calibration.h"
#include "features/ros/stereo_info_geometry.h"
#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"

namespace sigma_robot {

using sensor_msgs::CameraInfo;
using sensor_msgs::CameraInfoConstPtr;
using sensor_msgs::Image;
using sensor_msgs::ImageConstPtr;

class SiftStereoNodelet : public nodelet::Nodelet {
  using ExactPolicy = message_filters::sync_policies::ExactTime<Image, Image, CameraInfo, CameraInfo>;
  using ApproxPolicy =
      message_filters::sync_policies::ApproximateTime<Image, Image, CameraInfo, CameraInfo>;

 public:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    bool approximate = false;
    int queue = 10;
    pnh.param("approximate_sync", approximate, false);
    pnh.param("queue_size", queue, 10);
    pnh.param("sync_warn_period", warn_period_, 5.0);
    // roslaunch turns value="true"/"false" into a bool: both types are accepted.
    std::string mode_error;
    mode_ = sigma::rectifiedModeParam(pnh, &mode_error);
    if (!mode_error.empty()) NODELET_ERROR("sift_stereo: %s", mode_error.c_str());

    // Parameters -> dynamic_reconfigure server (it reads ~params as its initial values).
    for (const auto& w : sigma::outOfRangeParams<SiftStereoConfig>(pnh)) NODELET_WARN("sift_stereo: %s", w.c_str());
    reconfigure_ = std::make_unique<dynamic_reconfigure::Server<SiftStereoConfig>>(reconfigure_mutex_, pnh);
    reconfigure_->setCallback([this](SiftStereoConfig& c, uint32_t) { configure(c); });

    it_ = std::make_unique<image_transport::ImageTransport>(nh);
    features_pub_ = nh.advertise<StereoFeatures>("stereo/features", 5);
    debug_pub_ = it_->advertise("stereo/features_image", 1);

    left_sub_.subscribe(*it_, "stereo/left/image_raw", queue);
    right_sub_.subscribe(*it_, "stereo/right/image_raw", queue);
    left_info_sub_.subscribe(nh, "stereo/left/camera_info", queue);
    right_info_sub_.subscribe(nh, "stereo/right/camera_info", queue);
    using boost::placeholders::_1;
    using boost::placeholders::_2;
    using boost::placeholders::_3;
    using boost::placeholders::_4;
    left_sub_.registerCallback(boost::bind(&SiftStereoNodelet::countLeft, this, _1));
    right_sub_.registerCallback(boost::bind(&SiftStereoNodelet::countRight, this, _1));
    left_info_sub_.registerCallback(boost::bind(&SiftStereoNodelet::countInfo, this, _1));
    const auto cb = boost::bind(&SiftStereoNodelet::onPair, this, _1, _2, _3, _4);
    if (approximate) {
      approx_ = std::make_unique<message_filters::Synchronizer<ApproxPolicy>>(
          ApproxPolicy(queue), left_sub_, right_sub_, left_info_sub_, right_info_sub_);
      approx_->registerCallback(cb);
    } else {
      exact_ = std::make_unique<message_filters::Synchronizer<ExactPolicy>>(
          ExactPolicy(queue), left_sub_, right_sub_, left_info_sub_, right_info_sub_);
      exact_->registerCallback(cb);
    }
    watchdog_ = nh.createWallTimer(ros::WallDuration(warn_period_), [this](const ros::WallTimerEvent&) {
      checkInputs();
    });
    NODELET_INFO("sift_stereo: %s sync of %s, %s + camera_info", approximate ? "approximate" : "exact",
                 left_sub_.getTopic().c_str(), right_sub_.getTopic().c_str());
  }

 private:
  void countLeft(const ImageConstPtr&) { ++left_count_; }
  void countRight(const ImageConstPtr&) { ++right_count_; }
  void countInfo(const CameraInfoConstPtr&) { ++info_count_; }

  void configure(const SiftStereoConfig& c) {
    sigma::SiftStereoParams p;
    p.max_keypoints = c.max_keypoints;
    p.keypoint_reference_area = c.keypoint_reference_area;
    p.octave_layers = c.octave_layers;
    p.first_octave = c.first_octave;
    p.contrast_threshold = c.contrast_threshold;
    p.edge_threshold = c.edge_threshold;
    p.ratio = c.ratio;
    p.mutual = c.mutual;
    p.max_descriptor_distance = c.max_descriptor_distance;
    p.row_tolerance = c.row_tolerance;
    p.epipolar_tolerance = c.epipolar_tolerance;
    p.min_disparity = c.min_disparity;
    p.max_disparity = c.max_disparity;
    p.max_scale_ratio = c.max_scale_ratio;
    p.subpixel = c.subpixel;
    p.subpixel_half_window = c.subpixel_half_window;
    p.subpixel_min_zncc = c.subpixel_min_zncc;
    p.uniqueness_ratio = c.uniqueness_ratio;
    p.uniqueness_half_window = c.uniqueness_half_window;
    p.pixel_sigma = c.pixel_sigma;
    p.disparity_sigma = c.disparity_sigma;
    std::lock_guard<std::mutex> lock(params_mutex_);
    matcher_.setParams(p);
  }

  // Inputs arrive but nothing is synchronized: say which part is missing.
  void checkInputs() {
    const long l = left_count_.exchange(0), r = right_count_.exchange(0), i = info_count_.exchange(0);
    const long s = synced_count_.exchange(0);
    if (s > 0 || (l == 0 && r == 0)) return;
    if (i == 0)
      NODELET_WARN("sift_stereo: %ld left / %ld right images but no camera_info on %s in %.0f s; "
                   "not publishing features", l, r, left_info_sub_.getTopic().c_str(), warn_period_);
    else
      NODELET_WARN("sift_stereo: %ld left / %ld right images and %ld camera_info in %.0f s but no "
                   "synchronized set (stamps differ? try ~approximate_sync:=true)", l, r, i,
                   warn_period_);
  }

  // The stereo geometry of one camera_info pair, built once per calibration.
  struct Geometry {
    CameraInfo left, right;  // what it was built from
    std::string error;       // non-empty: the pair is unusable
    sigma::StereoInfoGeometry g;
  };

  std::string infoTopics() const {
    return left_info_sub_.getTopic() + " / " + right_info_sub_.getTopic();
  }

  // Rebuilds geometry_ when the camera_info pair differs from the one it was built from.
  void updateGeometry(const CameraInfo& li, const CameraInfo& ri) {
    if (geometry_ && sigma::sameCalibration(geometry_->left, li) &&
        sigma::sameCalibration(geometry_->right, ri))
      return;
    auto g = std::make_unique<Geometry>();
    g->left = li;
    g->right = ri;
    try {
      g->g = sigma::stereoGeometryFromInfo(li, ri, mode_);
      const sigma::StereoCamera& c = g->g.camera;
      const char* how = mode_ == sigma::RectifiedMode::kAuto ? "auto" : "forced";
      if (g->g.rectified)
        NODELET_INFO("sift_stereo: rectified camera_info on %s (%s): fx %.2f, baseline %.4f m",
                     infoTopics().c_str(), how, c.fx, c.baseline);
      else
        NODELET_INFO("sift_stereo: raw camera_info on %s (%s: %s): matching unrectified images, "
                     "%s, rectified (camera_info R, P) fx %.2f cx %.2f cy %.2f, baseline %.4f m",
                     infoTopics().c_str(), how, g->g.why_raw.c_str(), li.distortion_model.c_str(),
                     c.fx, c.cx, c.cy, c.baseline);
    } catch (const std::exception& e) {
      g->error = e.what();
    }
    std::lock_guard<std::mutex> lock(params_mutex_);
    geometry_ = std::move(g);
  }

  void onPair(const ImageConstPtr& l, const ImageConstPtr& r, const CameraInfoConstPtr& li,
              const CameraInfoConstPtr& ri) {
    ++synced_count_;
    updateGeometry(*li, *ri);
    const Geometry& geo = *geometry_;
    const sigma::StereoInfoGeometry& g = geo.g;
    if (!geo.error.empty()) {
      NODELET_ERROR_THROTTLE(5.0, "sift_stereo: unusable camera_info on %s: %s; not publishing "
                             "features", infoTopics().c_str(), geo.error.c_str());
      return;
    }
    const sigma::StereoCamera& cam = g.camera;
    cv_bridge::CvImageConstPtr lc, rc;
    try {
      lc = cv_bridge::toCvShare(l, "mono8");
      rc = cv_bridge::toCvShare(r, "mono8");
    } catch (const cv_bridge::Exception& e) {
      NODELET_WARN_THROTTLE(5.0, "sift_stereo: cannot convert %s image to mono8: %s",
                            l->encoding.c_str(), e.what());
      return;
    }
    if (lc->image.cols != cam.width || lc->image.rows != cam.height ||
        rc->image.size() != lc->image.size()) {
      NODELET_WARN_THROTTLE(5.0, "sift_stereo: image sizes %dx%d / %dx%d do not match camera_info "
                            "%dx%d", lc->image.cols, lc->image.rows, rc->image.cols, rc->image.rows,
                            cam.width, cam.height);
      return;
    }
    sigma::StereoFrame frame;
    {  // raw pairs: matchUnrectified, points rotated into the raw left optical frame
      std::lock_guard<std::mutex> lock(params_mutex_);
      frame = sigma::matchStereoPair(matcher_, g, lc->image, rc->image);
    }
    frame.stamp = l->header.stamp.toSec();
    StereoFeatures msg = sigma::toMsg(frame, li->header.frame_id);
    msg.header.stamp = l->header.stamp;
    features_pub_.publish(msg);
    NODELET_DEBUG("sift_stereo: %d/%d keypoints, %zu matches", frame.left_keypoints,
                  frame.right_keypoints, frame.features.size());
    if (debug_pub_.getNumSubscribers() > 0) {
      cv::Mat dl, dr;
      sigma::rectifiedImages(g, lc->image, rc->image, &dl, &dr);
      cv_bridge::CvImage out(l->header, "bgr8", sigma::drawStereoMatches(dl, dr, frame));
      debug_pub_.publish(out.toImageMsg());
    }
  }

  std::mutex params_mutex_;
  sigma::SiftStereoMatcher matcher_;
  sigma::RectifiedMode mode_ = sigma::RectifiedMode::kAuto;
  std::unique_ptr<Geometry> geometry_;  // written only by onPair (one callback at a time)
  boost::recursive_mutex reconfigure_mutex_;
  std::unique_ptr<dynamic_reconfigure::Server<SiftStereoConfig>> reconfigure_;
  std::unique_ptr<image_transport::ImageTransport> it_;
  image_transport::SubscriberFilter left_sub_, right_sub_;
  message_filters::Subscriber<CameraInfo> left_info_sub_, right_info_sub_;
  std::unique_ptr<message_filters::Synchronizer<ExactPolicy>> exact_;
  std::unique_ptr<message_filters::Synchronizer<ApproxPolicy>> approx_;
  ros::Publisher features_pub_;
  image_transport::Publisher debug_pub_;
  ros::WallTimer watchdog_;
  double warn_period_ = 5.0;
  std::atomic<long> left_count_{0}, right_count_{0}, info_count_{0}, synced_count_{0};
};

}  // namespace sigma_robot

PLUGINLIB_EXPORT_CLASS(sigma_robot::SiftStereoNodelet, nodelet::Nodelet)
