#include "common/tum_io.h"

#include <cstdio>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "common/atomic_file.h"

namespace sigma {

std::string tumLine(const StampedPose& p) {
  const Eigen::Quaterniond q(p.pose.linear());
  const Eigen::Vector3d t = p.pose.translation();
  std::ostringstream os;
  os << std::fixed << std::setprecision(6) << p.t << ' ' << std::setprecision(6) << t.x() << ' '
     << t.y() << ' ' << t.z() << ' ' << std::setprecision(9) << q.x() << ' ' << q.y() << ' '
     << q.z() << ' ' << q.w();
  return os.str();
}

void writeTum(const std::string& path, const std::vector<StampedPose>& poses) {
  AtomicFile out(path);
  for (const auto& p : poses) out.stream() << tumLine(p) << '\n';
  out.commit();
}

std::vector<StampedPose> readTum(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open TUM trajectory '" + path + "'");
  std::vector<StampedPose> out;
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream is(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (!(is >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
      throw std::runtime_error(path + ":" + std::to_string(n) +
                               ": expected 't x y z qx qy qz qw', got '" + line + "'");
    StampedPose p;
    p.t = t;
    p.pose.linear() = Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
    p.pose.translation() << x, y, z;
    out.push_back(p);
  }
  return out;
}

}  // namespace sigma
