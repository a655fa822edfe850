// A recorded stereo sequence on disk: discovery of the image pairs of a folder in one of the
// supported layouts, and reading of one pair (ROS-free; the capture nodelet publishes it).
//
// Layouts (detected in this order):
//   left_right  FOLDER/left/*.png, FOLDER/right/*.png, optional FOLDER/times.txt
//   kitti       FOLDER/image_0/*.png, FOLDER/image_1/*.png, optional FOLDER/times.txt
//               (KITTI odometry: image_0 = left grey, image_1 = right grey)
//   euroc       FOLDER/mav0/cam0/data/<ns>.png, FOLDER/mav0/cam1/data/<ns>.png (or FOLDER/cam0,
//               FOLDER/cam1 when FOLDER is mav0); the time of an image is its file name in
//               nanoseconds, or camN/data.csv ("#timestamp [ns],filename") when present.
// Images are .png .jpg .jpeg .pgm .ppm .bmp .tif .tiff, sorted by name with digit runs compared
// as numbers (img2 < img10). times.txt holds one time in seconds per line, one line per pair,
// strictly increasing ('#' starts a comment). left/right pairs are matched by sort order
// (left_right, kitti) or by equal timestamps (euroc); any count mismatch is an error.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace sigma {

struct StereoSequenceItem {
  std::string left, right;  // image paths
  double time = 0;          // [s] from times.txt / EuRoC; index / 15 Hz when the layout has none
};

class StereoSequence {
 public:
  // Discovers the pairs of `folder`. Throws std::runtime_error naming the folder or file when
  // the folder is missing, has no known layout, no images, different left/right counts or
  // timestamps, or a malformed times.txt / data.csv.
  explicit StereoSequence(const std::string& folder);

  const std::string& folder() const { return folder_; }
  const std::string& layout() const { return layout_; }  // "left_right", "kitti" or "euroc"
  bool hasTimes() const { return has_times_; }           // times from the files, not invented
  size_t size() const { return items_.size(); }
  const StereoSequenceItem& item(size_t i) const { return items_.at(i); }

  // Reads pair i, 8-bit grey when `mono` else 8-bit BGR. Throws std::runtime_error naming the
  // file when an image is unreadable or the two images differ in size.
  void read(size_t i, bool mono, cv::Mat* left, cv::Mat* right) const;

 private:
  std::string folder_, layout_;
  bool has_times_ = false;
  std::vector<StereoSequenceItem> items_;
};

// "img2.png" < "img10.png": digit runs compare as numbers, the rest as characters.
bool naturalLess(const std::string& a, const std::string& b);

}  // namespace sigma
