#include "camera/stereo_sequence.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace fs = std::filesystem;

namespace sigma {
namespace {

const double kDefaultRate = 15.0;  // [Hz] invented times when the layout has none

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

bool isImage(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  static const char* kExt[] = {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".bmp", ".tif", ".tiff"};
  return std::any_of(std::begin(kExt), std::end(kExt), [&](const char* e) { return ext == e; });
}

std::vector<std::string> listImages(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (it->is_regular_file(ec) && isImage(it->path())) names.push_back(it->path().filename().string());
  }
  if (ec) throw std::runtime_error("cannot list folder " + dir.string() + ": " + ec.message());
  if (names.empty()) {
    throw std::runtime_error("folder " + dir.string() +
                             " has no images (.png .jpg .jpeg .pgm .ppm .bmp .tif .tiff)");
  }
  std::sort(names.begin(), names.end(), naturalLess);
  return names;
}

std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r\n");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r\n");
  return s.substr(a, b - a + 1);
}

// times.txt: one time [s] per line, strictly increasing.
std::vector<double> readTimes(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error("cannot read " + file.string());
  std::vector<double> times;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    std::istringstream s(line);
    double t;
    std::string rest;
    if (!(s >> t) || (s >> rest)) {
      throw std::runtime_error(file.string() + " line " + std::to_string(n) + ": '" + line +
                               "' is not one time in seconds");
    }
    if (!times.empty() && !(t > times.back())) {
      std::ostringstream m;
      m << file.string() << " line " << n << ": time " << t << " is not after the previous "
        << times.back();
      throw std::runtime_error(m.str());
    }
    times.push_back(t);
  }
  return times;
}

bool parseNs(const std::string& s, int64_t* ns) {
  if (s.empty() || s.size() > 19) return false;
  if (!std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); })) return false;
  *ns = std::stoll(s);
  return true;
}

// EuRoC camera folder: <ns> -> file path, from data.csv or from the file names.
std::map<int64_t, std::string> eurocCamera(const fs::path& cam) {
  const fs::path data = cam / "data";
  std::map<int64_t, std::string> out;
  const fs::path csv = cam / "data.csv";
  std::error_code ec;
  if (fs::exists(csv, ec)) {
    std::ifstream in(csv);
    if (!in) throw std::runtime_error("cannot read " + csv.string());
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      line = trim(line);
      if (line.empty() || line[0] == '#') continue;
      const size_t comma = line.find(',');
      int64_t ns;
      if (comma == std::string::npos || !parseNs(trim(line.substr(0, comma)), &ns)) {
        throw std::runtime_error(csv.string() + " line " + std::to_string(n) + ": '" + line +
                                 "' is not 'timestamp [ns],filename'");
      }
      const fs::path file = data / trim(line.substr(comma + 1));
      if (!fs::exists(file, ec)) {
        throw std::runtime_error(csv.string() + " line " + std::to_string(n) + ": image " +
                                 file.string() + " does not exist");
      }
      out[ns] = file.string();
    }
    if (out.empty()) throw std::runtime_error(csv.string() + " lists no images");
    return out;
  }
  for (const std::string& name : listImages(data)) {
    int64_t ns;
    if (!parseNs(fs::path(name).stem().string(), &ns)) {
      throw std::runtime_error("EuRoC image " + (data / name).string() +
                               " is not named <timestamp in ns>.png (and " + csv.string() +
                               " is missing)");
    }
    out[ns] = (data / name).string();
  }
  return out;
}

}  // namespace

bool naturalLess(const std::string& a, const std::string& b) {
  size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      size_t i2 = i, j2 = j;
      while (i2 < a.size() && std::isdigit(static_cast<unsigned char>(a[i2]))) ++i2;
      while (j2 < b.size() && std::isdigit(static_cast<unsigned char>(b[j2]))) ++j2;
      std::string da = a.substr(i, i2 - i), db = b.substr(j, j2 - j);
      da.erase(0, std::min(da.find_first_not_of('0'), da.size()));
      db.erase(0, std::min(db.find_first_not_of('0'), db.size()));
      if (da.size() != db.size()) return da.size() < db.size();
      if (da != db) return da < db;
      i = i2;
      j = j2;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  if ((a.size() - i) != (b.size() - j)) return (a.size() - i) < (b.size() - j);
  return a < b;
}

StereoSequence::StereoSequence(const std::string& folder) : folder_(folder) {
  const fs::path root(folder);
  std::error_code ec;
  if (!fs::exists(root, ec)) throw std::runtime_error("image folder " + folder + " does not exist");
  if (!isDir(root)) throw std::runtime_error("image folder " + folder + " is not a directory");

  // Layouts with left/right sub-folders paired by sort order.
  struct Named {
    const char* layout;
    const char* left;
    const char* right;
  };
  for (const Named& n : {Named{"left_right", "left", "right"}, Named{"kitti", "image_0", "image_1"}}) {
    const bool l = isDir(root / n.left), r = isDir(root / n.right);
    if (!l && !r) continue;
    if (l != r) {
      throw std::runtime_error("image folder " + folder + " has " + (l ? n.left : n.right) +
                               "/ but no " + (l ? n.right : n.left) + "/");
    }
    layout_ = n.layout;
    const std::vector<std::string> left = listImages(root / n.left);
    const std::vector<std::string> right = listImages(root / n.right);
    if (left.size() != right.size()) {
      throw std::runtime_error("left/right image counts differ: " + (root / n.left).string() +
                               " has " + std::to_string(left.size()) + ", " +
                               (root / n.right).string() + " has " + std::to_string(right.size()));
    }
    std::vector<double> times;
    if (fs::exists(root / "times.txt", ec)) {
      times = readTimes(root / "times.txt");
      if (times.size() != left.size()) {
        throw std::runtime_error((root / "times.txt").string() + " has " +
                                 std::to_string(times.size()) + " times for " +
                                 std::to_string(left.size()) + " image pairs");
      }
      has_times_ = true;
    }
    for (size_t i = 0; i < left.size(); ++i) {
      items_.push_back({(root / n.left / left[i]).string(), (root / n.right / right[i]).string(),
                        has_times_ ? times[i] : i / kDefaultRate});
    }
    return;
  }

  // EuRoC: mav0/cam0 + mav0/cam1 (or cam0 + cam1 directly), paired by timestamp.
  for (const fs::path& base : {root / "mav0", root}) {
    const bool l = isDir(base / "cam0" / "data"), r = isDir(base / "cam1" / "data");
    if (!l && !r) continue;
    if (l != r) {
      throw std::runtime_error("EuRoC folder " + base.string() + " has " + (l ? "cam0" : "cam1") +
                               "/data but no " + (l ? "cam1" : "cam0") + "/data");
    }
    layout_ = "euroc";
    const auto left = eurocCamera(base / "cam0");
    const auto right = eurocCamera(base / "cam1");
    if (left.size() != right.size()) {
      throw std::runtime_error("left/right image counts differ: " + (base / "cam0").string() +
                               " has " + std::to_string(left.size()) + ", " +
                               (base / "cam1").string() + " has " + std::to_string(right.size()));
    }
    for (const auto& [ns, path] : left) {
      auto r = right.find(ns);
      if (r == right.end()) {
        throw std::runtime_error("EuRoC left image " + path + " has no right image with timestamp " +
                                 std::to_string(ns) + " ns in " + (base / "cam1").string());
      }
      items_.push_back({path, r->second, ns * 1e-9});
    }
    has_times_ = true;
    return;
  }
  throw std::runtime_error("image folder " + folder +
                           " has no stereo layout: expected left/ + right/, image_0/ + image_1/ "
                           "(KITTI) or mav0/cam0/data + mav0/cam1/data (EuRoC)");
}

void StereoSequence::read(size_t i, bool mono, cv::Mat* left, cv::Mat* right) const {
  if (i >= items_.size()) {
    throw std::out_of_range("image folder " + folder_ + ": pair " + std::to_string(i) + " of " +
                            std::to_string(items_.size()));
  }
  const StereoSequenceItem& it = items_[i];
  const int flags = mono ? cv::IMREAD_GRAYSCALE : cv::IMREAD_COLOR;
  *left = cv::imread(it.left, flags);
  if (left->empty()) throw std::runtime_error("cannot read image " + it.left);
  *right = cv::imread(it.right, flags);
  if (right->empty()) throw std::runtime_error("cannot read image " + it.right);
  if (left->size() != right->size()) {
    std::ostringstream s;
    s << "stereo images differ in size: " << it.left << " is " << left->cols << "x" << left->rows
      << ", " << it.right << " is " << right->cols << "x" << right->rows;
    throw std::runtime_error(s.str());
  }
}

}  // namespace sigma
