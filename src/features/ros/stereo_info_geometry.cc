#include "features/ros/stereo_info_geometry.h"

#include <stdexcept>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "features/sift_stereo_matcher.h"
#include "features/stereo_calibration.h"

namespace sigma {
namespace {

cv::Mat rotationOf(const sensor_msgs::CameraInfo& info) {
  cv::Mat R(3, 3, CV_64F);
  for (int i = 0; i < 9; ++i) R.at<double>(i / 3, i % 3) = info.R[i];
  return R;
}

cv::Mat projectionOf(const sensor_msgs::CameraInfo& info) {
  cv::Mat P(3, 4, CV_64F);
  for (int i = 0; i < 12; ++i) P.at<double>(i / 4, i % 4) = info.P[i];
  return P;
}

}  // namespace

StereoInfoGeometry stereoGeometryFromInfo(const sensor_msgs::CameraInfo& left,
                                          const sensor_msgs::CameraInfo& right,
                                          RectifiedMode mode, const std::string& where) {
  if (!where.empty()) {
    try {
      return stereoGeometryFromInfo(left, right, mode);
    } catch (const std::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  StereoInfoGeometry g;
  const std::string why = whyNotRectified(left, right);
  g.rectified = mode == RectifiedMode::kRectified || (mode == RectifiedMode::kAuto && why.empty());
  g.camera = rectifiedCameraFromInfo(left, right);
  if (g.rectified) return g;
  g.why_raw = why.empty() ? "~rectified is false" : why;
  StereoCalibration calib;
  calibrationFromInfo(left, right, &calib);
  auto rect = std::make_shared<StereoRectification>(calib, rotationOf(left), rotationOf(right),
                                                    projectionOf(left), projectionOf(right));
  g.R1 = rect->leftRotation();
  g.camera = rect->camera();  // = P's camera (same numbers as above)
  g.rectification = rect;
  return g;
}

StereoFrame matchStereoPair(const SiftStereoMatcher& matcher, const StereoInfoGeometry& g,
                            const cv::Mat& left, const cv::Mat& right, StereoMatchStats* stats) {
  if (g.rectified) return matcher.match(left, right, g.camera, stats);
  StereoFrame frame = matcher.matchUnrectified(left, right, *g.rectification, stats);
  // matchUnrectified triangulates in the rectified left frame; the frame of the features is
  // the raw left optical frame.
  rectifiedToRawLeft(g.R1, &frame);
  return frame;
}

void rectifiedImages(const StereoInfoGeometry& g, const cv::Mat& left, const cv::Mat& right,
                     cv::Mat* left_rect, cv::Mat* right_rect) {
  if (g.rectified) {
    *left_rect = left;
    *right_rect = right;
    return;
  }
  g.rectification->rectifyImages(left, right, left_rect, right_rect);
}

RectifiedMode rectifiedModeParam(const ros::NodeHandle& pnh, std::string* error) {
  if (error) error->clear();
  std::string mode = "auto";
  XmlRpc::XmlRpcValue v;
  if (pnh.getParam("rectified", v)) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeBoolean)
      mode = static_cast<bool>(v) ? "true" : "false";
    else if (v.getType() == XmlRpc::XmlRpcValue::TypeString)
      mode = static_cast<std::string>(v);
    else
      mode = v.toXml();
  }
  try {
    return parseRectifiedMode(mode);
  } catch (const std::invalid_argument& e) {
    if (error) *error = std::string("~") + e.what() + "; using \"auto\"";
    return RectifiedMode::kAuto;
  }
}

}  // namespace sigma
