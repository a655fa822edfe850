// mcl_render_3d: renders a hand-held (full 6-DoF) stereo run in a simulator world into a bag
// with the layout of sim_record (docs: sim_record --help), for sigma-MCL's 3-D tracking test
// (the thesis' S3 run). The camera moves along an ellipse in the room at walking pace, looking
// along the direction of travel, while its height changes (camera_z +- height_amp) and it
// pitches (+- pitch_amp) and rolls (+- roll_amp). The base_link -> camera_link transform in /tf
// carries the 3-D part, /ground_truth/odom the planar part, so BagStereoReader's
// groundTruthCamera() is the true 6-DoF camera pose; /odom = the planar part (no noise).
//
//   rosrun sigma_robot mcl_render_3d --world office --out run3d.bag [--frames 150] [--seed 0]
//       [--rate 5] [--center 8.2,5.1] [--axes 3.6,1.9] [--step 0.05] [--height-amp 0.35]
//       [--pitch-amp 15] [--roll-amp 8]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <ros/package.h>
#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include "common/cli_args.h"
#include "common/pose.h"
#include "common/tum_io.h"
#include "sim/ros/sim_msgs.h"
#include "sim/sim_robot.h"
#include "sim/stereo_renderer.h"
#include "sim/world.h"

namespace {
const char* kUsage =
    "usage: mcl_render_3d --world NAME|FILE.yaml --out RUN.bag [--frames 150] [--seed 0]\n"
    "       [--rate 5] [--center X,Y] [--axes A,B] [--step 0.05] [--height-amp 0.35]\n"
    "       [--pitch-amp 15] [--roll-amp 8]\n";

bool pair2(const std::string& s, double* a, double* b) {
  return std::sscanf(s.c_str(), "%lf,%lf", a, b) == 2;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace sigma;
  std::string world_arg, out;
  int frames = 150;
  unsigned seed = 0;
  double rate = 5, cx = 8.2, cy = 5.1, ax = 3.6, ay = 1.9, step = 0.05, h_amp = 0.35,
         pitch_amp = 15, roll_amp = 8;
  try {
    for (sigma::ArgCursor args(argc, argv); args.next();) {
      const std::string a = args.flag();
      auto value = [&] { return args.value(); };
      if (a == "--world") world_arg = value();
      else if (a == "--out") out = value();
      else if (a == "--frames") frames = std::stoi(value());
      else if (a == "--seed") seed = static_cast<unsigned>(std::stoul(value()));
      else if (a == "--rate") rate = std::stod(value());
      else if (a == "--center") { if (!pair2(value(), &cx, &cy)) throw std::invalid_argument("--center X,Y"); }
      else if (a == "--axes") { if (!pair2(value(), &ax, &ay)) throw std::invalid_argument("--axes A,B"); }
      else if (a == "--step") step = std::stod(value());
      else if (a == "--height-amp") h_amp = std::stod(value());
      else if (a == "--pitch-amp") pitch_amp = std::stod(value());
      else if (a == "--roll-amp") roll_amp = std::stod(value());
      else if (a == "-h" || a == "--help") { std::fputs(kUsage, stdout); return 0; }
      else throw std::invalid_argument("unknown argument " + a);
    }
    if (world_arg.empty() || out.empty()) throw std::invalid_argument("--world and --out are required");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcl_render_3d: %s\n%s", e.what(), kUsage);
    return 2;
  }
  try {
    std::string world_path = world_arg;
    if (world_path.find(".yaml") == std::string::npos)
      world_path = ros::package::getPath("sigma_robot") + "/worlds/" + world_arg + ".yaml";
    const sim::World world = sim::loadWorld(world_path);
    const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
    sim::RenderOptions ro;
    ro.seed = seed;
    sim::SimRobotParams rp;
    sim::SimRobot robot(world, cam, Eigen::Vector3d(cx + ax, cy, M_PI / 2), rp, ro);
    const Eigen::Isometry3d link_left = robot.cameraLinkToLeft(),
                            link_right = robot.cameraLinkToRight();
    sim::StereoRenderer renderer(world, cam, ro);
    const sim::SimFrames F;
    const std::string tmp = out + ".tmp";
    rosbag::Bag bag(tmp, rosbag::bagmode::Write);
    const double t0 = 1.0;
    {
      tf2_msgs::TFMessage st;
      st.transforms.push_back(sim::transformMsg(link_left, ros::Time(t0), F.camera, F.left));
      st.transforms.push_back(sim::transformMsg(link_right, ros::Time(t0), F.camera, F.right));
      bag.write("/tf_static", ros::Time(t0), st);
    }
    const double perim = 2 * M_PI * std::sqrt((ax * ax + ay * ay) / 2);
    const double dphi = step / perim * 2 * M_PI;
    std::vector<StampedPose> gt;
    double zmin = 1e9, zmax = -1e9, pmax = 0;
    for (int k = 0; k < frames; ++k) {
      const ros::Time stamp(t0 + k / rate);
      const double phi = k * dphi;
      const double x = cx + ax * std::cos(phi), y = cy + ay * std::sin(phi);
      const double yaw = std::atan2(ay * std::cos(phi), -ax * std::sin(phi));
      const double z = rp.camera_z + h_amp * std::sin(2.3 * phi);
      const double pitch = pitch_amp * M_PI / 180 * std::sin(3.1 * phi + 0.5);
      const double roll = roll_amp * M_PI / 180 * std::sin(4.3 * phi + 1.0);
      const Eigen::Isometry3d world_base = poseFromXYYaw(x, y, yaw);
      const Eigen::Isometry3d base_link =
          poseFromRpyXyz((Vector6d() << roll, pitch, 0, rp.camera_x, 0, z).finished());
      const Eigen::Isometry3d T_world_left = world_base * base_link * link_left;
      cv::Mat l, r;
      renderer.render(T_world_left, stamp.toSec(), &l, &r);
      const Eigen::Vector3d planar(x, y, yaw);
      for (const char* topic : {"/odom", "/ground_truth/odom"})
        bag.write(topic, stamp, sim::odometryMsg(planar, 0, 0, stamp,
                                                 std::string(topic) == "/odom" ? F.odom : F.world,
                                                 F.base, Eigen::Vector3d::Zero()));
      tf2_msgs::TFMessage tf;
      tf.transforms.push_back(sim::transformMsg(world_base, stamp, F.odom, F.base));
      tf.transforms.push_back(sim::transformMsg(base_link, stamp, F.base, F.camera));
      bag.write("/tf", stamp, tf);
      bag.write("/stereo/left/image_raw", stamp, sim::imageMsg(l, stamp, F.left));
      bag.write("/stereo/right/image_raw", stamp, sim::imageMsg(r, stamp, F.right));
      bag.write("/stereo/left/camera_info", stamp, sim::cameraInfoMsg(cam, false, stamp, F.left));
      bag.write("/stereo/right/camera_info", stamp, sim::cameraInfoMsg(cam, true, stamp, F.right));
      gt.push_back({stamp.toSec(), T_world_left});
      zmin = std::min(zmin, T_world_left.translation().z());
      zmax = std::max(zmax, T_world_left.translation().z());
      pmax = std::max(pmax, std::abs(pitch));
    }
    bag.close();
    std::filesystem::rename(tmp, out);
    const std::string base = out.size() > 4 && out.substr(out.size() - 4) == ".bag"
                                 ? out.substr(0, out.size() - 4) : out;
    writeTum(base + ".gt.tum", gt);
    std::printf("{\"bag\":\"%s\",\"frames\":%d,\"camera_z_min\":%.3f,\"camera_z_max\":%.3f,"
                "\"max_pitch_deg\":%.1f}\n", out.c_str(), frames, zmin, zmax, pmax * 180 / M_PI);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mcl_render_3d: %s\n", e.what());
    return 1;
  }
  return 0;
}
