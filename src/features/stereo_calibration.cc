#include "features/stereo_calibration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/LU>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "common/atomic_file.h"

namespace sigma {
namespace {

cv::Mat readMat(const cv::FileStorage& fs, const std::string& path, const std::string& key,
                int rows, int cols) {
  cv::Mat m;
  fs[key] >> m;
  if (m.empty())
    throw std::runtime_error(path + ": missing matrix '" + key + "'");
  m.convertTo(m, CV_64F);
  if (m.total() != static_cast<size_t>(rows * cols) && !(key[0] == 'D' && m.total() >= 4))
    throw std::runtime_error(path + ": matrix '" + key + "' must have " +
                             std::to_string(rows * cols) + " elements, has " +
                             std::to_string(m.total()));
  if (key[0] == 'D') return m.reshape(1, 1).clone();
  return m.reshape(1, rows).clone();
}

double readNumber(const cv::FileStorage& fs, const std::string& path, const std::string& key) {
  const cv::FileNode n = fs[key];
  if (n.empty() || (!n.isReal() && !n.isInt()))
    throw std::runtime_error(path + ": missing number '" + key + "'");
  return static_cast<double>(n);
}

// cv::undistortPoints' default (5 iterations) leaves ~0.03 px at the image corners of a
// k1 = -0.2 lens; these iterate to 1e-6 px.
const cv::TermCriteria kUndistortCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30,
                                          1e-9);

Eigen::Matrix3d toEigen3(const cv::Mat& m) {
  Eigen::Matrix3d e;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) e(r, c) = m.at<double>(r, c);
  return e;
}

}  // namespace

StereoCalibration loadStereoCalibration(const std::string& path) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": not a readable OpenCV YAML/XML file: " + e.what());
  }
  if (!fs.isOpened()) throw std::runtime_error(path + ": cannot open calibration file");
  StereoCalibration c;
  c.size = cv::Size(static_cast<int>(readNumber(fs, path, "image_width")),
                    static_cast<int>(readNumber(fs, path, "image_height")));
  if (c.size.width <= 0 || c.size.height <= 0)
    throw std::runtime_error(path + ": image_width/image_height must be positive");
  if (!fs["K1"].empty()) {
    c.K1 = readMat(fs, path, "K1", 3, 3);
    c.D1 = readMat(fs, path, "D1", 1, 5);
    c.K2 = readMat(fs, path, "K2", 3, 3);
    c.D2 = readMat(fs, path, "D2", 1, 5);
    c.R = readMat(fs, path, "R", 3, 3);
    c.T = readMat(fs, path, "T", 3, 1);
    if (!fs["rms"].empty()) c.rms = static_cast<double>(fs["rms"]);
    if (c.K1.at<double>(0, 0) <= 0 || c.K2.at<double>(0, 0) <= 0)
      throw std::runtime_error(path + ": K1/K2 focal lengths must be positive");
    if (cv::norm(c.T) <= 0) throw std::runtime_error(path + ": T (baseline) is zero");
    return c;
  }
  if (fs["fx"].empty())
    throw std::runtime_error(path + ": neither a raw (K1, D1, K2, D2, R, T) nor a rectified "
                             "(fx, fy, cx, cy, baseline) calibration");
  c.rectified = true;
  StereoCamera& cam = c.rectified_camera;
  cam.width = c.size.width;
  cam.height = c.size.height;
  cam.fx = readNumber(fs, path, "fx");
  cam.fy = readNumber(fs, path, "fy");
  cam.cx = readNumber(fs, path, "cx");
  cam.cy = readNumber(fs, path, "cy");
  cam.baseline = readNumber(fs, path, "baseline");
  if (cam.fx <= 0 || cam.fy <= 0 || cam.baseline <= 0)
    throw std::runtime_error(path + ": fx, fy and baseline must be positive");
  return c;
}

void saveStereoCalibration(const std::string& path, const StereoCalibration& c) {
  const bool xml = path.size() > 4 && path.substr(path.size() - 4) == ".xml";
  cv::FileStorage fs(xml ? ".xml" : ".yaml",
                     cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << c.size.width << "image_height" << c.size.height;
  if (c.rectified) {
    const StereoCamera& k = c.rectified_camera;
    fs << "fx" << k.fx << "fy" << k.fy << "cx" << k.cx << "cy" << k.cy << "baseline"
       << k.baseline;
  } else {
    fs << "K1" << c.K1 << "D1" << c.D1 << "K2" << c.K2 << "D2" << c.D2 << "R" << c.R << "T"
       << c.T << "rms" << c.rms;
  }
  const std::string text = fs.releaseAndGetString();
  AtomicFile out(path);
  out.stream() << text;
  out.commit();
}

bool findChessboard(const cv::Mat& image, cv::Size pattern, std::vector<cv::Point2f>* corners) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  corners->clear();
  if (!cv::findChessboardCorners(grey, pattern, *corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE))
    return false;
  cv::cornerSubPix(grey, *corners, cv::Size(7, 7), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 50, 1e-3));
  return true;
}

StereoCalibration calibrateStereoChessboard(const std::vector<cv::Mat>& lefts,
                                            const std::vector<cv::Mat>& rights,
                                            cv::Size pattern, double square_size,
                                            std::vector<int>* used_views) {
  if (lefts.size() != rights.size() || lefts.empty())
    throw std::runtime_error("calibrateStereoChessboard: need as many left as right views");
  std::vector<cv::Point3f> board;
  for (int r = 0; r < pattern.height; ++r)
    for (int c = 0; c < pattern.width; ++c)
      board.emplace_back(static_cast<float>(c * square_size),
                         static_cast<float>(r * square_size), 0.f);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> pl, pr;
  if (used_views) used_views->clear();
  const cv::Size size = lefts[0].size();
  for (size_t i = 0; i < lefts.size(); ++i) {
    if (lefts[i].size() != size || rights[i].size() != size)
      throw std::runtime_error("calibrateStereoChessboard: view " + std::to_string(i) +
                               " has a different image size");
    std::vector<cv::Point2f> cl, cr;
    if (!findChessboard(lefts[i], pattern, &cl) || !findChessboard(rights[i], pattern, &cr))
      continue;
    object.push_back(board);
    pl.push_back(cl);
    pr.push_back(cr);
    if (used_views) used_views->push_back(static_cast<int>(i));
  }
  if (object.size() < 3)
    throw std::runtime_error("calibrateStereoChessboard: the board was found in only " +
                             std::to_string(object.size()) + " views (need 3)");
  StereoCalibration c;
  c.size = size;
  // Intrinsics per camera first, then the extrinsics with refined intrinsics.
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(object, pl, size, c.K1, c.D1, rv, tv);
  cv::calibrateCamera(object, pr, size, c.K2, c.D2, rv, tv);
  cv::Mat E, F;
  c.rms = cv::stereoCalibrate(
      object, pl, pr, c.K1, c.D1, c.K2, c.D2, size, c.R, c.T, E, F, cv::CALIB_USE_INTRINSIC_GUESS,
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-6));
  for (cv::Mat* m : {&c.K1, &c.D1, &c.K2, &c.D2, &c.R, &c.T}) m->convertTo(*m, CV_64F);
  c.D1 = c.D1.reshape(1, 1);
  c.D2 = c.D2.reshape(1, 1);
  c.T = c.T.reshape(1, 3);
  return c;
}

StereoRectification::StereoRectification(const StereoCalibration& calib, double alpha)
    : calib_(calib) {
  if (calib.rectified) {
    camera_ = calib.rectified_camera;
    const StereoCamera& k = camera_;
    P1_ = (cv::Mat_<double>(3, 4) << k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0);
    P2_ = P1_.clone();
    P2_.at<double>(0, 3) = -k.fx * k.baseline;
    R1_ = cv::Mat::eye(3, 3, CV_64F);
    R2_ = cv::Mat::eye(3, 3, CV_64F);
    calib_.K1 = calib_.K2 = P1_.colRange(0, 3).clone();
    calib_.D1 = calib_.D2 = cv::Mat::zeros(1, 5, CV_64F);
    calib_.R = cv::Mat::eye(3, 3, CV_64F);
    calib_.T = (cv::Mat_<double>(3, 1) << -k.baseline, 0, 0);
    calib_.size = cv::Size(k.width, k.height);
  } else {
    cv::Mat Q;
    cv::stereoRectify(calib.K1, calib.D1, calib.K2, calib.D2, calib.size, calib.R, calib.T,
                      R1_, R2_, P1_, P2_, Q, cv::CALIB_ZERO_DISPARITY, alpha, calib.size);
    setCameraFromProjections();
  }
  initMaps();
}

StereoRectification::StereoRectification(const StereoCalibration& calib, const cv::Mat& R1,
                                         const cv::Mat& R2, const cv::Mat& P1,
                                         const cv::Mat& P2)
    : calib_(calib) {
  if (calib.rectified)
    throw std::runtime_error("StereoRectification: a given R1, R2, P1, P2 needs a raw "
                             "calibration (K1, D1, K2, D2, R, T), not a rectified one");
  auto check = [](const cv::Mat& m, int rows, int cols, const char* name) {
    if (m.rows != rows || m.cols != cols || m.channels() != 1)
      throw std::runtime_error(std::string("StereoRectification: ") + name + " must be " +
                               std::to_string(rows) + "x" + std::to_string(cols) + ", is " +
                               std::to_string(m.rows) + "x" + std::to_string(m.cols));
    cv::Mat d;
    m.convertTo(d, CV_64F);
    return d;
  };
  R1_ = check(R1, 3, 3, "R1");
  R2_ = check(R2, 3, 3, "R2");
  P1_ = check(P1, 3, 4, "P1");
  P2_ = check(P2, 3, 4, "P2");
  for (const cv::Mat* R : {&R1_, &R2_}) {
    const Eigen::Matrix3d e = toEigen3(*R);
    const double orth = (e.transpose() * e - Eigen::Matrix3d::Identity()).norm();
    if (!(orth < 1e-6) || !(e.determinant() > 0))
      throw std::runtime_error(std::string("StereoRectification: ") +
                               (R == &R1_ ? "R1" : "R2") + " is not a rotation (|R^T R - I| = " +
                               std::to_string(orth) + ")");
  }
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(a)); };
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 3; ++c)
      if (!same(P1_.at<double>(k, c), P2_.at<double>(k, c)))
        throw std::runtime_error("StereoRectification: P1 and P2 differ in element (" +
                                 std::to_string(k) + "," + std::to_string(c) + "): " +
                                 std::to_string(P1_.at<double>(k, c)) + " vs " +
                                 std::to_string(P2_.at<double>(k, c)) +
                                 " (a rectified pair shares fx, fy, cx, cy)");
  if (P1_.at<double>(0, 3) != 0 || P1_.at<double>(1, 3) != 0 || P1_.at<double>(2, 3) != 0)
    throw std::runtime_error("StereoRectification: P1's last column must be zero");
  if (!(P1_.at<double>(0, 0) > 0) || !(P1_.at<double>(1, 1) > 0))
    throw std::runtime_error("StereoRectification: P1 focal lengths must be > 0");
  setCameraFromProjections();
  // The given rectification must be the one of R, T: both rectified cameras share one
  // orientation (R2 R R1^T = I) and the right one sits at +baseline on the rectified x axis.
  const Eigen::Matrix3d Rr = toEigen3(R2_) * toEigen3(calib_.R) * toEigen3(R1_).transpose();
  const Eigen::Vector3d t(calib_.T.at<double>(0), calib_.T.at<double>(1), calib_.T.at<double>(2));
  const Eigen::Vector3d tr = toEigen3(R2_) * t;
  const double rot_err = (Rr - Eigen::Matrix3d::Identity()).norm();
  const double t_err = (tr - Eigen::Vector3d(-camera_.baseline, 0, 0)).norm();
  if (!(rot_err < 1e-5) || !(t_err < 1e-5 * std::max(1.0, t.norm()) + 1e-6))
    throw std::runtime_error(
        "StereoRectification: R1, R2, P1, P2 do not rectify the calibration's R, T "
        "(|R2 R R1^T - I| = " + std::to_string(rot_err) + ", |R2 T + (baseline, 0, 0)| = " +
        std::to_string(t_err) + " m)");
  initMaps();
}

void StereoRectification::setCameraFromProjections() {
  if (std::abs(P2_.at<double>(1, 3)) > 1e-6 * std::abs(P2_.at<double>(0, 3)) + 1e-9)
    throw std::runtime_error("StereoRectification: vertical stereo pairs are not supported");
  camera_.width = calib_.size.width;
  camera_.height = calib_.size.height;
  camera_.fx = P1_.at<double>(0, 0);
  camera_.fy = P1_.at<double>(1, 1);
  camera_.cx = P1_.at<double>(0, 2);
  camera_.cy = P1_.at<double>(1, 2);
  camera_.baseline = -P2_.at<double>(0, 3) / P2_.at<double>(0, 0);
  if (!(camera_.baseline > 0))
    throw std::runtime_error("StereoRectification: the right camera is not to the right of "
                             "the left one (baseline " + std::to_string(camera_.baseline) +
                             "); swap the images");
}

Eigen::Matrix3d StereoRectification::leftRotation() const { return toEigen3(R1_); }

void StereoRectification::initMaps() {
  cv::initUndistortRectifyMap(calib_.K1, calib_.D1, R1_, P1_, calib_.size, CV_32FC1, map1x_,
                              map1y_);
  cv::initUndistortRectifyMap(calib_.K2, calib_.D2, R2_, P2_, calib_.size, CV_32FC1, map2x_,
                              map2y_);
  const Eigen::Matrix3d K1 = toEigen3(calib_.K1), K2 = toEigen3(calib_.K2);
  const Eigen::Matrix3d R = toEigen3(calib_.R);
  const Eigen::Vector3d t(calib_.T.at<double>(0), calib_.T.at<double>(1),
                          calib_.T.at<double>(2));
  Eigen::Matrix3d tx;
  tx << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  F_ = K2.inverse().transpose() * tx * R * K1.inverse();
}

std::vector<cv::Point2f> StereoRectification::rectifyLeft(
    const std::vector<cv::Point2f>& raw) const {
  std::vector<cv::Point2f> out;
  if (!raw.empty())
    cv::undistortPoints(raw, out, calib_.K1, calib_.D1, R1_, P1_, kUndistortCriteria);
  return out;
}

std::vector<cv::Point2f> StereoRectification::rectifyRight(
    const std::vector<cv::Point2f>& raw) const {
  std::vector<cv::Point2f> out;
  if (!raw.empty())
    cv::undistortPoints(raw, out, calib_.K2, calib_.D2, R2_, P2_, kUndistortCriteria);
  return out;
}

std::vector<cv::Point2f> StereoRectification::undistortLeft(
    const std::vector<cv::Point2f>& raw) const {
  std::vector<cv::Point2f> out;
  if (!raw.empty())
    cv::undistortPoints(raw, out, calib_.K1, calib_.D1, cv::noArray(), calib_.K1,
                        kUndistortCriteria);
  return out;
}

std::vector<cv::Point2f> StereoRectification::undistortRight(
    const std::vector<cv::Point2f>& raw) const {
  std::vector<cv::Point2f> out;
  if (!raw.empty())
    cv::undistortPoints(raw, out, calib_.K2, calib_.D2, cv::noArray(), calib_.K2,
                        kUndistortCriteria);
  return out;
}

double StereoRectification::epipolarDistance(const cv::Point2f& xl, const cv::Point2f& xr) const {
  const Eigen::Vector3d l = F_ * Eigen::Vector3d(xl.x, xl.y, 1.0);
  const double n = std::hypot(l.x(), l.y());
  if (n <= 0) return 1e30;
  return std::abs(l.x() * xr.x + l.y() * xr.y + l.z()) / n;
}

void StereoRectification::rectifyImages(const cv::Mat& left, const cv::Mat& right,
                                        cv::Mat* left_rect, cv::Mat* right_rect) const {
  cv::remap(left, *left_rect, map1x_, map1y_, cv::INTER_LINEAR);
  cv::remap(right, *right_rect, map2x_, map2y_, cv::INTER_LINEAR);
}

}  // namespace sigma
