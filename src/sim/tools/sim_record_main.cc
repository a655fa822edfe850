// sim_record: drives the simulated robot through the waypoints of a path file in simulated
// time (as fast as the CPU allows) and writes a bag with the stereo images, camera_info, odom,
// tf, ground truth and /sim/contacts (std_msgs/UInt32, cumulative, when it changes), plus <out>.gt.tum (left optical frame in the world, one row per stereo
// frame). Same arguments and seed -> same messages.
//
//   rosrun sigma_robot sim_record --world office --path PATH.csv --out run.bag [--seed N]
//       [--resolution 320x240] [--rate 15] [--speed 0.3] [--turn-rate 20] [more: --help]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>

#include <ros/package.h>
#include <ros/time.h>
#include <rosbag/bag.h>
#include <std_msgs/UInt32.h>
#include <tf2_msgs/TFMessage.h>

#include "common/tum_io.h"
#include "sim/ros/sim_msgs.h"
#include "sim/sim_robot.h"
#include "sim/waypoint_driver.h"

namespace {

const char* kUsage =
    "usage: sim_record --world NAME|FILE.yaml --path PATH.csv --out RUN.bag [options]\n"
    "  --seed N            noise seed (pixel noise, odometry noise) [0]\n"
    "  --resolution WxH    image size [320x240]\n"
    "  --rate HZ           stereo frame rate [15]\n"
    "  --speed M_S         cruise speed [0.3]\n"
    "  --turn-rate DEG_S   turn-in-place rate [20]\n"
    "  --hfov DEG          horizontal field of view [66]\n"
    "  --baseline M        stereo baseline [0.12]\n"
    "  --tilt DEG          camera tilt, positive looks down [0]\n"
    "  --noise SIGMA       pixel noise std in grey levels [2]\n"
    "  --exposure S        motion blur: |yaw rate| * fx * exposure px [0 = off]\n"
    "  --gain G            illumination gain [1]\n"
    "  --illumination A,P  gain changes: gain * (1 + A sin(2 pi t / P)) [0,20 = off]\n"
    "  --odom-noise L,A,D  odometry noise: m/sqrt(m), rad/sqrt(rad), rad/sqrt(m) [0.02,0.02,0.01]\n"
    "  --odom-bias S,T     systematic odometry errors: distance, rotation scale [0,0]\n"
    "                      (e.g. 0.01,0.02: reads 1 % long, turns 2 % large)\n"
    "  --odom-rate HZ      odom/tf rate, >= 50 recommended [50]\n"
    "  --depth             also write the true left depth (/stereo/left/depth, 32FC1, metres)\n"
    "  --color             also write the left view in colour (/stereo/left/image_color, bgr8;\n"
    "                      grey surfaces, skin-coloured faces)\n"
    "  --compress lz4|bz2  bag compression [none]\n"
    "  --start-time S      stamp of the first message [1.0]\n"
    "  --max-time S        give up after this much simulated time [3600]\n"
    "  --walkers-yield     walkers stop for the robot (off: the scripted drive does not avoid\n"
    "                      people, a walker waiting for it in a corridor would block it)\n"
    "NAME resolves to <sigma_robot>/worlds/NAME.yaml. The robot starts at the first waypoint\n"
    "facing the second. Writes RUN.bag and RUN.gt.tum (both atomically: temp file + rename).\n";

[[noreturn]] void usage(const std::string& msg) {
  std::cerr << "sim_record: " << msg << "\n" << kUsage;
  std::exit(2);
}

double toNum(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(v))
    usage(flag + " expects a number, got '" + s + "'");
  return v;
}

std::string resolveWorld(const std::string& w) {
  if (w.find('/') != std::string::npos || (w.size() > 5 && w.substr(w.size() - 5) == ".yaml"))
    return w;
  const std::string pkg = ros::package::getPath("sigma_robot");
  if (pkg.empty()) usage("cannot find package sigma_robot to resolve world '" + w + "'");
  return pkg + "/worlds/" + w + ".yaml";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace sigma;
  using namespace sigma::sim;
  std::string world_arg, path_arg, out;
  std::string compress = "none";
  unsigned seed = 0;
  int width = 320, height = 240;
  double rate = 15, hfov = 66, baseline = 0.12, tilt = 0, start_time = 1.0, max_time = 3600;
  double odom_rate = 50;
  bool depth = false, color = false;
  WaypointDriverParams drive;
  SimRobotParams rp;
  // The scripted drive does not avoid people and the robot's disc cannot pass a person's: a
  // walker that waited for the robot (the simulator node's ~walkers_yield) would wait forever
  // in front of it. Off here unless asked for (the people then walk past the robot).
  rp.walkers_yield = false;
  RenderOptions ro;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto val = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (a == "--world") world_arg = val();
    else if (a == "--path") path_arg = val();
    else if (a == "--out") out = val();
    else if (a == "--seed") seed = static_cast<unsigned>(toNum(a, val()));
    else if (a == "--resolution") {
      const std::string r = val();
      if (std::sscanf(r.c_str(), "%dx%d", &width, &height) != 2 || width < 16 || height < 16)
        usage("--resolution expects WxH, e.g. 320x240, got '" + r + "'");
    } else if (a == "--rate") rate = toNum(a, val());
    else if (a == "--speed") drive.speed = toNum(a, val());
    else if (a == "--turn-rate") drive.turn_rate = toNum(a, val()) * M_PI / 180;
    else if (a == "--hfov") hfov = toNum(a, val());
    else if (a == "--baseline") baseline = toNum(a, val());
    else if (a == "--tilt") tilt = toNum(a, val()) * M_PI / 180;
    else if (a == "--noise") ro.pixel_noise_sigma = toNum(a, val());
    else if (a == "--exposure") rp.exposure = toNum(a, val());
    else if (a == "--gain") ro.gain = toNum(a, val());
    else if (a == "--illumination") {
      const std::string s = val();
      if (std::sscanf(s.c_str(), "%lf,%lf", &rp.illumination_amplitude,
                      &rp.illumination_period) != 2 || rp.illumination_period <= 0)
        usage("--illumination expects A,P with P > 0, got '" + s + "'");
    }
    else if (a == "--odom-rate") odom_rate = toNum(a, val());
    else if (a == "--odom-bias") {
      const std::string s = val();
      if (std::sscanf(s.c_str(), "%lf,%lf", &rp.base.odom_scale_error, &rp.base.odom_turn_error) != 2)
        usage("--odom-bias expects S,T, got '" + s + "'");
    } else if (a == "--odom-noise") {
      const std::string s = val();
      if (std::sscanf(s.c_str(), "%lf,%lf,%lf", &rp.base.odom_noise_lin, &rp.base.odom_noise_ang,
                      &rp.base.odom_noise_drift) != 3)
        usage("--odom-noise expects L,A,D, got '" + s + "'");
    } else if (a == "--depth") depth = true;
    else if (a == "--walkers-yield") rp.walkers_yield = true;
    else if (a == "--color") color = true;
    else if (a == "--compress") compress = val();
    else if (a == "--start-time") start_time = toNum(a, val());
    else if (a == "--max-time") max_time = toNum(a, val());
    else usage("unknown argument '" + a + "'");
  }
  if (world_arg.empty() || path_arg.empty() || out.empty())
    usage("--world, --path and --out are required");
  if (rate <= 0 || rate > 200) usage("--rate must be in (0, 200]");
  if (drive.speed <= 0 || drive.turn_rate <= 0) usage("--speed and --turn-rate must be > 0");
  if (compress != "none" && compress != "lz4" && compress != "bz2")
    usage("--compress must be none, lz4 or bz2");
  if (start_time <= 0) usage("--start-time must be > 0");

  try {
    ros::Time::init();
    const World world = loadWorld(resolveWorld(world_arg));
    const auto wp = loadPath(path_arg);
    if (wp.size() < 2) throw std::runtime_error(path_arg + ": needs at least 2 waypoints");
    checkPathClear(world, wp, rp.robot_radius, path_arg);
    const StereoCamera cam = StereoCamera::fromFov(width, height, hfov * M_PI / 180, baseline);
    rp.base.seed = seed;
    ro.seed = seed;
    const Eigen::Vector2d d0 = wp[1] - wp[0];
    SimRobot robot(world, cam, Eigen::Vector3d(wp[0].x(), wp[0].y(), std::atan2(d0.y(), d0.x())),
                   rp, ro);
    robot.setTilt(tilt);
    const double t_offset = start_time - robot.time();
    WaypointDriver driver(wp, drive);

    const std::string base = out.size() > 4 && out.substr(out.size() - 4) == ".bag"
                                 ? out.substr(0, out.size() - 4) : out;
    const std::string tmp = out + ".tmp";
    rosbag::Bag bag(tmp, rosbag::bagmode::Write);
    if (compress == "lz4") bag.setCompression(rosbag::compression::LZ4);
    if (compress == "bz2") bag.setCompression(rosbag::compression::BZ2);

    const SimFrames F;
    const int substeps = std::max(1, static_cast<int>(std::ceil(100.0 / rate)));  // >= 100 Hz
    const double dt = 1.0 / (rate * substeps);
    const int odom_every = std::max(1, static_cast<int>(std::floor(substeps * rate / odom_rate)));
    const Eigen::Vector3d odom_var(1e-4, 1e-4, 1e-4);
    auto stampOf = [&](double t) { return ros::Time(t + t_offset); };
    {
      tf2_msgs::TFMessage st;
      const ros::Time s = stampOf(robot.time());
      st.transforms.push_back(transformMsg(robot.cameraLinkToLeft(), s, F.camera, F.left));
      st.transforms.push_back(transformMsg(robot.cameraLinkToRight(), s, F.camera, F.right));
      bag.write("/tf_static", s, st);
    }
    std::vector<StampedPose> gt;
    long step = 0, frames = 0;
    unsigned last_contacts = ~0u;  // the first odometry step writes the count (0)
    bool done = false;
    double settle = 0, distance = 0;
    const ros::WallTime wall0 = ros::WallTime::now();
    while (true) {
      const ros::Time stamp = stampOf(robot.time());
      if (step % odom_every == 0 || step % substeps == 0) {  // also at every frame stamp
        const DiffDriveBase& b = robot.base();
        bag.write("/odom", stamp, odometryMsg(b.odomPose(), b.linearVelocity(),
                                               b.angularVelocity(), stamp, F.odom, F.base,
                                               odom_var));
        bag.write("/ground_truth/odom", stamp,
                  odometryMsg(b.truePose(), b.linearVelocity(), b.angularVelocity(), stamp,
                              F.world, F.base, Eigen::Vector3d::Zero()));
        tf2_msgs::TFMessage tf;
        tf.transforms.push_back(transformMsg(robot.odomToBase(), stamp, F.odom, F.base));
        tf.transforms.push_back(transformMsg(robot.baseToCameraLink(), stamp, F.base, F.camera));
        bag.write("/tf", stamp, tf);
        if (robot.contacts() != last_contacts) {
          std_msgs::UInt32 c;
          c.data = last_contacts = robot.contacts();
          bag.write("/sim/contacts", stamp, c);
        }
      }
      if (step % substeps == 0) {
        cv::Mat l, r, dpt, col;
        robot.render(&l, &r, depth ? &dpt : nullptr, color ? &col : nullptr);
        bag.write("/stereo/left/image_raw", stamp, imageMsg(l, stamp, F.left));
        bag.write("/stereo/right/image_raw", stamp, imageMsg(r, stamp, F.right));
        bag.write("/stereo/left/camera_info", stamp, cameraInfoMsg(cam, false, stamp, F.left));
        bag.write("/stereo/right/camera_info", stamp, cameraInfoMsg(cam, true, stamp, F.right));
        if (depth) bag.write("/stereo/left/depth", stamp, imageMsg(dpt, stamp, F.left));
        if (color) bag.write("/stereo/left/image_color", stamp, imageMsg(col, stamp, F.left));
        gt.push_back({stamp.toSec(), robot.worldToLeftOptical()});
        ++frames;
        if (done && settle >= 0.5) break;
      }
      double v = 0, w = 0;
      if (!done && !driver.command(robot.base().truePose(), &v, &w)) done = true;
      if (done) settle += dt;
      robot.setCommand(v, w);
      const Eigen::Vector2d before = robot.base().truePose().head<2>();
      robot.step(dt);
      distance += (robot.base().truePose().head<2>() - before).norm();
      ++step;
      if (robot.time() > max_time) {
        std::ostringstream s;
        s << path_arg << ": did not reach waypoint " << driver.target() + 1 << " within "
          << max_time << " s of simulated time (robot at " << robot.base().truePose().x() << ","
          << robot.base().truePose().y() << ")";
        throw std::runtime_error(s.str());
      }
    }
    bag.close();
    writeTum(base + ".gt.tum", gt);
    if (std::rename(tmp.c_str(), out.c_str()) != 0)
      throw std::runtime_error(out + ": cannot rename " + tmp);
    const double wall = (ros::WallTime::now() - wall0).toSec();
    std::printf("{\"bag\": \"%s\", \"gt\": \"%s.gt.tum\", \"frames\": %ld, \"sim_time_s\": %.2f, "
                "\"distance_m\": %.2f, \"wall_s\": %.2f, \"frames_per_wall_s\": %.1f}\n",
                out.c_str(), base.c_str(), frames, robot.time(), distance, wall,
                frames / std::max(1e-9, wall));
  } catch (const std::exception& e) {
    std::cerr << "sim_record: " << e.what() << "\n";
    std::remove((out + ".tmp").c_str());
    return 1;
  }
  return 0;
}
