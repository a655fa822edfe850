#include "features/ros/stereo_input.h"

#include <sys/stat.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "camera/stereo_sequence.h"

namespace sigma {
namespace {

bool isDirectory(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
bool isFile(const std::string& p) {
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

// 12 numbers of a "P0: ..." or bare row.
bool parseRow(const std::string& line, std::string* label, std::vector<double>* v) {
  std::istringstream in(line);
  std::string first;
  if (!(in >> first)) return false;
  v->clear();
  label->clear();
  if (!first.empty() && first.back() == ':') {
    *label = first.substr(0, first.size() - 1);
  } else {
    try {
      size_t n = 0;
      v->push_back(std::stod(first, &n));
      if (n != first.size()) return false;
    } catch (const std::exception&) {
      return false;
    }
  }
  double x;
  while (in >> x) v->push_back(x);
  return in.eof();
}

}  // namespace

void kittiCameraInfo(const std::string& calib_txt, int width, int height,
                     sensor_msgs::CameraInfo* left, sensor_msgs::CameraInfo* right) {
  std::ifstream in(calib_txt);
  if (!in) throw std::runtime_error(calib_txt + ": cannot read (KITTI calib.txt with rows P0 and P1)");
  std::vector<std::vector<double>> bare;
  std::vector<double> p0, p1;
  std::string line, label;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> v;
    if (!parseRow(line, &label, &v))
      throw std::runtime_error(calib_txt + ":" + std::to_string(no) + ": not a row of numbers");
    if (!label.empty() && label != "P0" && label != "P1") continue;  // P2, P3, Tr, ...
    if (v.size() != 12)
      throw std::runtime_error(calib_txt + ":" + std::to_string(no) + ": " +
                               std::to_string(v.size()) + " numbers, a 3x4 projection has 12");
    if (label == "P0") p0 = v;
    else if (label == "P1") p1 = v;
    else bare.push_back(v);
  }
  if (p0.empty() && bare.size() >= 1) p0 = bare[0];
  if (p1.empty() && bare.size() >= 2) p1 = bare[1];
  if (p0.empty() || p1.empty())
    throw std::runtime_error(calib_txt + ": needs P0 and P1 (the first two rows, or labelled 'P0:' 'P1:')");
  if (!(p0[0] > 0) || !(p0[5] > 0) || !(-p1[3] > 0))
    throw std::runtime_error(calib_txt + ": P0 needs positive fx, fy and P1 a negative P1[0,3] (= -fx * baseline)");
  auto fill = [&](const std::vector<double>& p, const std::string& frame, sensor_msgs::CameraInfo* c) {
    *c = sensor_msgs::CameraInfo();
    c->header.frame_id = frame;
    c->width = width;
    c->height = height;
    c->distortion_model = "plumb_bob";
    c->D.assign(5, 0.0);
    c->K = {p[0], p[1], p[2], p[4], p[5], p[6], p[8], p[9], p[10]};
    c->R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int k = 0; k < 12; ++k) c->P[k] = p[k];
  };
  fill(p0, "camera_left_optical_frame", left);
  fill(p1, "camera_left_optical_frame", right);
  right->K = left->K;  // rectified pair: one intrinsic matrix
}

std::vector<Eigen::Isometry3d> readKittiPoses(const std::string& poses_txt) {
  std::ifstream in(poses_txt);
  if (!in) throw std::runtime_error(poses_txt + ": cannot read");
  std::vector<Eigen::Isometry3d> poses;
  std::string line, label;
  for (int no = 1; std::getline(in, line); ++no) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> v;
    if (!parseRow(line, &label, &v) || v.size() != 12)
      throw std::runtime_error(poses_txt + ":" + std::to_string(no) +
                               ": expected 12 numbers (a row-major 3x4 [R|t])");
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) T.linear()(r, c) = v[4 * r + c];
      T.translation()(r) = v[4 * r + 3];
    }
    poses.push_back(T);
  }
  return poses;
}

struct StereoInput::Folder {
  std::unique_ptr<StereoSequence> seq;
  sensor_msgs::CameraInfo left, right;
  Eigen::Isometry3d base_to_cam = Eigen::Isometry3d::Identity();
  std::vector<double> times;
  std::vector<StampedPose> truth;
};

StereoInput::StereoInput(const std::string& source, const BagStereoTopics& topics, double rate)
    : source_(source), topics_(topics) {
  if (!isDirectory(source)) {
    bag_ = std::make_unique<BagStereoReader>(source, topics);
    return;
  }
  folder_ = std::make_unique<Folder>();
  Folder& f = *folder_;
  f.seq = std::make_unique<StereoSequence>(source);
  if (f.seq->size() == 0) throw std::runtime_error("folder " + source + ": no stereo pairs");
  cv::Mat l, r;
  f.seq->read(0, true, &l, &r);
  const std::string calib = source + "/calib.txt";
  if (!isFile(calib))
    throw std::runtime_error("folder " + source + ": no calib.txt (KITTI: rows P0 and P1); "
                             "for other calibrations publish the folder with stereo_capture_node "
                             "and camera_info YAMLs and record a bag (docs/robustness.md)");
  kittiCameraInfo(calib, l.cols, l.rows, &f.left, &f.right);
  if (!(rate > 0)) rate = 10;
  for (size_t i = 0; i < f.seq->size(); ++i)
    f.times.push_back(f.seq->hasTimes() ? f.seq->item(i).time : static_cast<double>(i) / rate);
  // base_link = left camera with x forward, y left, z up (REP 103 optical -> body).
  f.base_to_cam.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  const std::string poses = source + "/poses.txt";
  if (isFile(poses)) {
    const std::vector<Eigen::Isometry3d> T = readKittiPoses(poses);
    if (T.size() != f.seq->size())
      throw std::runtime_error(poses + ": " + std::to_string(T.size()) + " poses for " +
                               std::to_string(f.seq->size()) + " stereo pairs");
    // In a z-up world (REP 105): the first base_link, so that the planar constraint and the
    // grid of the map frame are horizontal: T_world_cam = T_base_cam * T_cam0_cam.
    for (size_t i = 0; i < T.size(); ++i) f.truth.push_back({f.times[i], f.base_to_cam * T[i]});
  }
}

StereoInput::~StereoInput() = default;

bool StereoInput::isFolder() const { return folder_ != nullptr; }

std::string StereoInput::where() const {
  if (folder_) return "folder " + source_ + ", calib.txt";
  return "bag " + source_ + ", topics " + topics_.left_info + " and " + topics_.right_info;
}

const sensor_msgs::CameraInfo& StereoInput::leftInfo() const {
  return folder_ ? folder_->left : bag_->leftInfo();
}
const sensor_msgs::CameraInfo& StereoInput::rightInfo() const {
  return folder_ ? folder_->right : bag_->rightInfo();
}
const Eigen::Isometry3d& StereoInput::baseToCamera() const {
  return folder_ ? folder_->base_to_cam : bag_->baseToCamera();
}
size_t StereoInput::size() const { return folder_ ? folder_->seq->size() : bag_->size(); }
size_t StereoInput::unpairedImages() const { return folder_ ? 0 : bag_->unpairedImages(); }

BagStereoPair StereoInput::pair(size_t i) const {
  if (!folder_) return bag_->pair(i);
  BagStereoPair p;
  folder_->seq->read(i, true, &p.left, &p.right);
  p.stamp = folder_->times.at(i);
  return p;
}

std::vector<StampedPose> StereoInput::groundTruthCamera() const {
  return folder_ ? folder_->truth : bag_->groundTruthCamera();
}

}  // namespace sigma
