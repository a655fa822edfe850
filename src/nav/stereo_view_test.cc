// The navigator's view chain (SGBM, floor mask, projection) on the simulator's rendered stereo
// views of reception, judged against the world's true grid: what the local layer would mark.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "nav/costmap.h"
#include "nav/floor_model.h"
#include "nav/obstacle_view.h"
#include "nav/sim_view.h"

namespace sigma {
namespace nav {
namespace {

const std::string kSrc = SIGMA_SOURCE_DIR;

struct ViewCount {
  int near = 0;     // obstacle points within 0.6 m of `target`
  int phantom = 0;  // those farther than 0.3 m from every true obstacle
};

// `frames` views at `pose` (x, y, yaw) with the head at the driving tilt (0.5 rad).
ViewCount countPoints(const sim::World& world, const Costmap& truth, const Eigen::Vector3d& pose,
                      const DisparityParams& dp, const Eigen::Vector2d& target, int frames = 5) {
  static const FloorModel floor = FloorModel::read(kSrc + "/models/floor_reception.yaml");
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  sim::RenderOptions ro;
  ro.seed = 1;
  sim::SimRobot robot(world, cam, pose, sim::SimRobotParams(), ro);
  robot.setTilt(0.5);
  ProjectionParams proj;
  proj.left_margin = dp.num_disparities;
  ViewCount n;
  for (int k = 0; k < frames; ++k) {
    cv::Mat disp, mask;
    stepAndView(&robot, 0.1, dp, floor, &disp, &mask);
    std::vector<Eigen::Vector2d> obst, fr;
    projectView(disp, mask, cam, robot.worldToLeftOptical(), proj, &obst, &fr);
    for (const auto& q : obst) {
      int cx, cy;
      if ((q - target).norm() >= 0.6) continue;
      ++n.near;
      if (!truth.cellOf(q, &cx, &cy) || truth.staticObstacleDistance(cx, cy) > 0.3) ++n.phantom;
    }
  }
  return n;
}

class ReceptionViews : public ::testing::Test {
 protected:
  ReceptionViews()
      : world_(sim::loadWorld(kSrc + "/worlds/reception.yaml")),
        truth_(GridMap::fromTrinaryPgm(kSrc + "/worlds/reception_grid.pgm", 0.15, {-0.1, -0.1}), CostmapParams()) {}
  sim::World world_;
  Costmap truth_;
};

// Approaching the home base (1.5, 6) from its side, the counter's corner stands at the image's
// left border; the wall pixels beside it, hidden from the right camera, took a 57 px match (0.6 m
// away) and stood as an obstacle beside the base: with SGBM's speckle window at 50 px the strip
// (4 x 20 px) survived and docks waited 0.2 m short. The default window (200 px) removes it.
TEST_F(ReceptionViews, CounterCornerLeavesNoPhantomBesideTheHomeBase) {
  const std::vector<Eigen::Vector3d> poses = {{2.01, 6.20, -159 * M_PI / 180}, {2.20, 6.30, -160 * M_PI / 180},
                                              {2.10, 6.25, -155 * M_PI / 180}};
  DisparityParams small;
  small.speckle_window = 50;
  int before = 0, after = 0;
  for (const auto& p : poses) {
    before += countPoints(world_, truth_, p, small, {1.5, 6}).phantom;
    after += countPoints(world_, truth_, p, DisparityParams(), {1.5, 6}).phantom;
  }
  EXPECT_GT(before, 100);  // the old window: the phantom is there
  EXPECT_EQ(after, 0);
}

// The filter must not blind the robot to people: seeded random poses 1-2 m from a standing
// person of reception's groups, facing them within +-10 deg (no other person nearer than
// 0.7 m to the robot); the person is marked in as many views as with the old window, less one.
TEST_F(ReceptionViews, StandingPeopleAreStillSeen) {
  std::vector<Eigen::Vector2d> people;
  for (const auto& p : world_.people)
    if (p.path.empty()) people.push_back(p.position);
  ASSERT_GE(people.size(), 10u);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0, 1);
  DisparityParams small;
  small.speckle_window = 50;
  int seen_small = 0, seen_default = 0, cases = 0;
  while (cases < 16) {
    const Eigen::Vector2d t = people[size_t(U(rng) * people.size()) % people.size()];
    const double r = 1.0 + U(rng), a = 2 * M_PI * U(rng);
    const Eigen::Vector2d x = t + r * Eigen::Vector2d(std::cos(a), std::sin(a));
    bool ok = x.x() > 0.6 && x.x() < 13.4 && x.y() > 0.6 && x.y() < 11.4;
    for (const auto& q : people) ok = ok && (q - x).norm() >= 0.7;
    if (!ok) continue;
    ++cases;
    const Eigen::Vector2d d = t - x;
    const Eigen::Vector3d pose(x.x(), x.y(), std::atan2(d.y(), d.x()) + (U(rng) - 0.5) * 0.35);
    seen_small += countPoints(world_, truth_, pose, small, t).near > 0;
    seen_default += countPoints(world_, truth_, pose, DisparityParams(), t).near > 0;
  }
  EXPECT_GE(seen_small, 14);
  EXPECT_GE(seen_default, seen_small - 1);  // 15 and 15 of 16 when written
}

}  // namespace
}  // namespace nav
}  // namespace sigma
