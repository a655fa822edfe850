// stereo_raw_bag: re-writes a bag of a rectified stereo camera (e.g. the simulator's) as the
// bag of a raw camera with a known calibration, for testing the raw-camera pipeline end to end.
//
//   rosrun sigma_robot stereo_raw_bag --in RECT.bag --out RAW.bag [--k1 -0.2] [--k2 0.05]
//       [--p1 0] [--p2 0] [--k3 0] [--focal-scale 1.15] [--left-rot 0,1.5,0] [--right-rot 0,1.5,0]
//       [--left-topic /stereo/left/image_raw] [--right-topic ...] [--left-info ...] [--right-info ...]
//
// The rectified camera (the input camera_info's P) stays what it is. Each raw camera gets
// K = P's intrinsics with the focal lengths times --focal-scale, plumb_bob D = (k1, k2, p1, p2,
// k3) and the rectification rotation R (--left-rot / --right-rot: rotation vector in degrees,
// x_rect = R x_raw). A raw pixel x shows what the rectified image shows at
// undistortPoints(x, K, D, R, P), i.e. the inverse of cv::initUndistortRectifyMap (bilinear,
// black outside the rectified image). camera_info: K, D, R, P exactly as above. tf: the
// transforms whose child is the left / right camera_info's frame become T * [R | 0] (the raw
// optical frames); every other message is copied, except other images in those two frames
// (e.g. the simulator's rectified depth), which no longer match them. Writes the bag
// atomically (temp + rename) and prints one JSON line:
//   {"pairs":..,"images":..,"tf_changed":..,"dropped":..,"max_model_error_px":..,
//    "outside_share":[left, right]}
// where max_model_error_px checks the map against the forward model (projectPoints) and
// outside_share is the share of raw pixels outside the rectified image (black; a real raw
// sensor has none: raise --focal-scale until it is 0).
#include <cstdio>
#include <cstdlib>
#include <unistd.h>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <cv_bridge/cv_bridge.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>

#include "common/cli_args.h"
#include "common/ros/conversions.h"

namespace {

const char* kUsage =
    "usage: stereo_raw_bag --in RECT.bag --out RAW.bag [--k1 -0.2] [--k2 0.05] [--p1 0]\n"
    "       [--p2 0] [--k3 0] [--focal-scale 1.15] [--left-rot 0,1.5,0] [--right-rot 0,1.5,0]\n"
    "       [--left-topic T] [--right-topic T] [--left-info T] [--right-info T]\n";

cv::Mat rotationFromDegrees(const std::string& text, const std::string& flag) {
  double v[3];
  char tail;
  if (std::sscanf(text.c_str(), "%lf,%lf,%lf%c", &v[0], &v[1], &v[2], &tail) != 3)
    throw std::invalid_argument(flag + " needs RX,RY,RZ in degrees, not '" + text + "'");
  cv::Mat rvec = (cv::Mat_<double>(3, 1) << v[0], v[1], v[2]);
  rvec *= M_PI / 180.0;
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  return R;
}

struct RawSide {
  cv::Mat K, D, R, P;
  cv::Mat map_x, map_y;  // raw pixel -> rectified pixel
  double outside = 0;    // share of raw pixels that see no rectified pixel (black)
  std::string frame;
};

// The raw camera of one side and its inverse map; returns the forward-model check [px].
double buildSide(const sensor_msgs::CameraInfo& info, double scale, const cv::Mat& D,
                 const cv::Mat& R, RawSide* s) {
  s->P = cv::Mat(3, 4, CV_64F);
  for (int i = 0; i < 12; ++i) s->P.at<double>(i / 4, i % 4) = info.P[i];
  s->K = (cv::Mat_<double>(3, 3) << scale * info.P[0], 0, info.P[2], 0, scale * info.P[5],
          info.P[6], 0, 0, 1);
  s->D = D.clone();
  s->R = R.clone();
  s->frame = info.header.frame_id;
  const int w = static_cast<int>(info.width), h = static_cast<int>(info.height);
  std::vector<cv::Point2f> raw;
  raw.reserve(static_cast<size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) raw.emplace_back(static_cast<float>(x), static_cast<float>(y));
  std::vector<cv::Point2f> rect;
  cv::undistortPoints(raw, rect, s->K, s->D, s->R, s->P,
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-12));
  long outside = 0;
  for (const cv::Point2f& r : rect)
    outside += r.x < 0 || r.y < 0 || r.x > w - 1 || r.y > h - 1;
  s->outside = static_cast<double>(outside) / rect.size();
  s->map_x.create(h, w, CV_32F);
  s->map_y.create(h, w, CV_32F);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      s->map_x.at<float>(y, x) = rect[static_cast<size_t>(y) * w + x].x;
      s->map_y.at<float>(y, x) = rect[static_cast<size_t>(y) * w + x].y;
    }
  // Forward check: rectified pixel -> ray in the rectified frame -> raw frame -> projectPoints.
  const cv::Mat Kp = s->P.colRange(0, 3);
  const cv::Mat M = s->R.t() * Kp.inv();
  double worst = 0;
  std::vector<cv::Point3d> rays;
  std::vector<cv::Point2f> where;
  for (int y = 0; y < h; y += 7)
    for (int x = 0; x < w; x += 7) {
      const cv::Point2f r = rect[static_cast<size_t>(y) * w + x];
      cv::Mat q = M * (cv::Mat_<double>(3, 1) << r.x, r.y, 1.0);
      rays.emplace_back(q.at<double>(0), q.at<double>(1), q.at<double>(2));
      where.emplace_back(static_cast<float>(x), static_cast<float>(y));
    }
  std::vector<cv::Point2d> back;
  cv::projectPoints(rays, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), s->K, s->D, back);
  for (size_t i = 0; i < back.size(); ++i)
    worst = std::max(worst, std::hypot(back[i].x - where[i].x, back[i].y - where[i].y));
  return worst;
}

void fillInfo(const RawSide& s, sensor_msgs::CameraInfo* info) {
  info->distortion_model = "plumb_bob";
  info->D.assign(5, 0.0);
  for (int i = 0; i < 5; ++i) info->D[i] = s.D.at<double>(i);
  for (int i = 0; i < 9; ++i) {
    info->K[i] = s.K.at<double>(i / 3, i % 3);
    info->R[i] = s.R.at<double>(i / 3, i % 3);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string in, out, left_topic = "/stereo/left/image_raw",
                       right_topic = "/stereo/right/image_raw",
                       left_info = "/stereo/left/camera_info",
                       right_info = "/stereo/right/camera_info";
  double k[5] = {-0.2, 0.05, 0, 0, 0}, scale = 1.15;
  cv::Mat R1, R2;
  try {
    R1 = rotationFromDegrees("0,1.5,0", "--left-rot");
    R2 = R1.clone();
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto num = [&] { return std::stod(args.value()); };
      if (a == "--in") in = args.value();
      else if (a == "--out") out = args.value();
      else if (a == "--k1") k[0] = num();
      else if (a == "--k2") k[1] = num();
      else if (a == "--p1") k[2] = num();
      else if (a == "--p2") k[3] = num();
      else if (a == "--k3") k[4] = num();
      else if (a == "--focal-scale") scale = num();
      else if (a == "--left-rot") R1 = rotationFromDegrees(args.value(), a);
      else if (a == "--right-rot") R2 = rotationFromDegrees(args.value(), a);
      else if (a == "--left-topic") left_topic = args.value();
      else if (a == "--right-topic") right_topic = args.value();
      else if (a == "--left-info") left_info = args.value();
      else if (a == "--right-info") right_info = args.value();
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (in.empty() || out.empty()) throw std::invalid_argument("--in and --out are required");
    if (!(scale > 0)) throw std::invalid_argument("--focal-scale must be > 0");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereo_raw_bag: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    rosbag::Bag bi;
    try {
      bi.open(in, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      throw std::runtime_error("cannot open bag " + in + ": " + e.what());
    }
    sensor_msgs::CameraInfo::ConstPtr info[2];
    for (int side = 0; side < 2; ++side) {
      const std::string& topic = side == 0 ? left_info : right_info;
      for (const rosbag::MessageInstance& m : rosbag::View(bi, rosbag::TopicQuery(topic))) {
        info[side] = m.instantiate<sensor_msgs::CameraInfo>();
        if (info[side]) break;
      }
      if (!info[side])
        throw std::runtime_error("bag " + in + ", topic " + topic + ": no sensor_msgs/CameraInfo");
    }
    try {
      sigma::stereoCameraFromInfo(*info[0], *info[1]);  // the input must be rectified
    } catch (const std::exception& e) {
      throw std::runtime_error("bag " + in + ": the input camera is not rectified: " + e.what());
    }
    const cv::Mat D = (cv::Mat_<double>(1, 5) << k[0], k[1], k[2], k[3], k[4]);
    RawSide side[2];
    const double err = std::max(buildSide(*info[0], scale, D, R1, &side[0]),
                                buildSide(*info[1], scale, D, R2, &side[1]));
    const std::string tmp = out + ".tmp." + std::to_string(getpid());
    struct RemoveUnlessCommitted {
      const std::string& path;
      bool done = false;
      ~RemoveUnlessCommitted() { if (!done) std::remove(path.c_str()); }
    } guard{tmp};
    long images = 0, pairs = 0, tf_changed = 0, dropped = 0;
    {
      rosbag::Bag bo(tmp, rosbag::bagmode::Write);
      for (const rosbag::MessageInstance& m : rosbag::View(bi)) {
        const std::string& topic = m.getTopic();
        if (topic == left_topic || topic == right_topic) {
          const RawSide& s = side[topic == left_topic ? 0 : 1];
          sensor_msgs::Image::ConstPtr img = m.instantiate<sensor_msgs::Image>();
          if (!img) throw std::runtime_error("bag " + in + ", topic " + topic + ": not an image");
          cv_bridge::CvImagePtr cv = cv_bridge::toCvCopy(img);
          if (cv->image.size() != s.map_x.size())
            throw std::runtime_error("bag " + in + ", topic " + topic +
                                     ": image size differs from camera_info");
          cv::Mat raw;
          cv::remap(cv->image, raw, s.map_x, s.map_y, cv::INTER_LANCZOS4, cv::BORDER_CONSTANT);
          cv->image = raw;
          bo.write(topic, m.getTime(), cv->toImageMsg());
          ++images;
          pairs += topic == left_topic;
        } else if (topic == left_info || topic == right_info) {
          sensor_msgs::CameraInfo ci = *m.instantiate<sensor_msgs::CameraInfo>();
          fillInfo(side[topic == left_info ? 0 : 1], &ci);
          bo.write(topic, m.getTime(), ci);
        } else if (m.getDataType() == "tf2_msgs/TFMessage") {
          tf2_msgs::TFMessage tf = *m.instantiate<tf2_msgs::TFMessage>();
          for (auto& t : tf.transforms) {
            for (const RawSide& s : side) {
              if (t.child_frame_id != s.frame || s.frame.empty()) continue;
              auto& q = t.transform.rotation;
              Eigen::Matrix3d R;
              for (int i = 0; i < 9; ++i) R(i / 3, i % 3) = s.R.at<double>(i / 3, i % 3);
              const Eigen::Quaterniond qn(
                  Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix() * R);
              q.w = qn.w();
              q.x = qn.x();
              q.y = qn.y();
              q.z = qn.z();
              ++tf_changed;
            }
          }
          bo.write(topic, m.getTime(), tf);
        } else if (m.getDataType() == "sensor_msgs/Image") {
          sensor_msgs::Image::ConstPtr img = m.instantiate<sensor_msgs::Image>();
          if (img && (img->header.frame_id == side[0].frame || img->header.frame_id == side[1].frame)) {
            ++dropped;
            continue;
          }
          bo.write(topic, m.getTime(), m);
        } else {
          bo.write(topic, m.getTime(), m);
        }
      }
      bo.close();
    }
    if (std::rename(tmp.c_str(), out.c_str()) != 0)
      throw std::runtime_error("cannot rename " + tmp + " to " + out);
    guard.done = true;
    std::printf("{\"pairs\":%ld,\"images\":%ld,\"tf_changed\":%ld,\"dropped\":%ld,"
                "\"max_model_error_px\":%.6f,\"outside_share\":[%.5f,%.5f]}\n", pairs, images,
                tf_changed, dropped, err, side[0].outside, side[1].outside);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereo_raw_bag: %s\n", e.what());
    return 1;
  }
  return 0;
}
