// SimRobot: frame chain with the tilt joint, collisions, illumination changes, motion blur.
#include "sim/sim_robot.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

namespace sigma {
namespace sim {
namespace {

const World& office() {
  static const World w = loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/office.yaml");
  return w;
}

TEST(SimRobot, FrameChainWithTilt) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  SimRobot r(office(), cam, Eigen::Vector3d(8, 5, M_PI / 2));
  Eigen::Isometry3d T = r.worldToLeftOptical();
  // Facing +y: camera 0.1 m ahead (+y), left camera 0.06 m to the left (-x), 1 m up.
  EXPECT_NEAR((T.translation() - Eigen::Vector3d(7.94, 5.1, 1.0)).norm(), 0, 1e-12);
  EXPECT_NEAR((T.linear().col(2) - Eigen::Vector3d(0, 1, 0)).norm(), 0, 1e-12);  // optical z
  EXPECT_NEAR((T.linear().col(1) - Eigen::Vector3d(0, 0, -1)).norm(), 0, 1e-12);  // optical y
  const Eigen::Isometry3d R = r.worldToBase() * r.baseToCameraLink() * r.cameraLinkToRight();
  EXPECT_NEAR((T.inverse() * R).translation().x(), 0.12, 1e-12);  // right at +baseline
  // The tilt joint moves at 1 rad/s toward the command; positive tilt looks down.
  r.setTiltCommand(0.3);
  r.step(0.1);
  EXPECT_NEAR(r.tilt(), 0.1, 1e-12);
  for (int k = 0; k < 30; ++k) r.step(0.01);
  EXPECT_NEAR(r.tilt(), 0.3, 1e-12);
  T = r.worldToLeftOptical();
  EXPECT_NEAR(T.linear().col(2).z(), -std::sin(0.3), 1e-12);
  EXPECT_NEAR(T.translation().z(), 1.0, 1e-12);  // the tilt axis passes through camera_link
  r.setTiltCommand(5.0);  // clamped to the joint limit
  for (int k = 0; k < 300; ++k) r.step(0.01);
  EXPECT_NEAR(r.tilt(), r.params().tilt_max, 1e-12);
}

TEST(SimRobot, StopsAtWalls) {
  const StereoCamera cam = StereoCamera::fromFov(64, 48, 1.15, 0.12);
  SimRobot r(office(), cam, Eigen::Vector3d(4, 8.5, M_PI / 2 - 0.3));  // toward wall y = 10
  bool bumped = false;
  r.setCommand(0.5, 0);
  for (int k = 0; k < 1000; ++k) {
    r.step(0.01);
    bumped |= r.bumped();
  }
  EXPECT_TRUE(bumped);
  // Stopped with the 0.25 m disc against the wall face at y = 10 - 0.075.
  EXPECT_LT(r.base().truePose().y(), 10 - 0.075 - 0.25 + 1e-9);
  EXPECT_GT(r.base().truePose().y(), 10 - 0.075 - 0.25 - 0.02);
}

TEST(SimRobot, IlluminationAndMotionBlur) {
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  SimRobotParams p;
  p.illumination_amplitude = 0.3;
  p.illumination_period = 4.0;
  RenderOptions ro;
  ro.pixel_noise_sigma = 0;
  SimRobot r(office(), cam, Eigen::Vector3d(8, 5, 0), p, ro);
  cv::Mat a, b;
  r.render(&a, nullptr);  // t = 0: gain 1
  for (int k = 0; k < 100; ++k) r.step(0.01);  // t = 1: gain 1.3
  r.render(&b, nullptr);
  const double ma = cv::mean(a)[0], mb = cv::mean(b)[0];
  EXPECT_NEAR(mb / ma, 1.3, 0.05);  // (a few pixels saturate at 255)

  // Turning at 1 rad/s with 20 ms exposure blurs by fx * 0.02 = 4.9 px horizontally.
  SimRobotParams q;
  q.exposure = 0.02;
  q.base.max_ang_acc = 0;
  SimRobot still(office(), cam, Eigen::Vector3d(8, 5, 0.5), q, ro);
  SimRobot turning(office(), cam, Eigen::Vector3d(8, 5, 0.5), q, ro);
  turning.setCommand(0, 1.0);
  turning.step(1e-6);
  still.step(1e-6);
  cv::Mat s, t, gs, gt;
  still.render(&s, nullptr);
  turning.render(&t, nullptr);
  cv::Sobel(s, gs, CV_32F, 1, 0);
  cv::Sobel(t, gt, CV_32F, 1, 0);
  const double es = cv::norm(gs), et = cv::norm(gt);
  EXPECT_LT(et, 0.75 * es) << "horizontal gradient energy still " << es << " turning " << et;
}

TEST(SimRobot, ClosedRoomsHaveNoCracks) {
  // Inside the office every ray hits floor, ceiling, a wall, a box or a poster: pixels with
  // zero depth, or pixels much farther than all 4 neighbours, would be cracks between
  // adjacent quads (wall pieces, lintels, box faces).
  const StereoCamera cam = StereoCamera::fromFov(320, 240, 66 * M_PI / 180, 0.12);
  long holes = 0, pixels = 0, isolated = 0;
  for (int k = 0; k < 40; ++k) {
    const double x = 1.5 + (k * 37 % 130) / 10.0, y = 1.5 + (k * 53 % 170) / 10.0;
    if (office().collides(x, y, 0.3)) continue;
    SimRobot at(office(), cam, Eigen::Vector3d(x, y, k * 0.7));
    at.setTilt(((k % 5) - 2) * 0.2);
    cv::Mat d;
    at.render(nullptr, nullptr, &d);
    holes += cv::countNonZero(d == 0);
    pixels += d.total();
    for (int v = 1; v + 1 < d.rows; ++v)
      for (int u = 1; u + 1 < d.cols; ++u) {
        const float z = d.at<float>(v, u);
        const float n = std::max(std::max(d.at<float>(v - 1, u), d.at<float>(v + 1, u)),
                                 std::max(d.at<float>(v, u - 1), d.at<float>(v, u + 1)));
        isolated += z > 1.2f * n;
      }
  }
  EXPECT_GT(pixels, 20 * 320 * 240);
  EXPECT_EQ(holes, 0);
  EXPECT_LE(isolated, 5) << isolated << " isolated far pixels";  // (0 measured)
  std::printf("%ld pixels: %ld without depth, %ld isolated far pixels\n", pixels, holes,
              isolated);
}


}  // namespace
}  // namespace sim
}  // namespace sigma

namespace sigma {
namespace sim {
namespace {

// A 10 x height m room with one walker going once along x = 6 from y = height - 0.5 down to
// y = 0.5 at 1 m/s, starting at start_time.
World roomWithWalker(double height, double start_time) {
  World w;
  w.min_x = 0;
  w.min_y = 0;
  w.max_x = 10;
  w.max_y = height;
  Person p;
  p.path = {{6.0, height - 0.5}, {6.0, 0.5}};
  p.speed = 1.0;
  p.start_time = start_time;
  p.once = true;
  w.people.push_back(p);
  return w;
}

// Contacts: one per start of touching (walls, boxes, people), people block the robot, and a
// scripted walker waits until its start time.
TEST(SimRobotContacts, CountsWallAndPersonContacts) {
  World w = roomWithWalker(4.0, 5.0);
  Eigen::Vector2d xy;
  double yaw;
  w.people[0].poseAt(4.0, &xy, &yaw);
  EXPECT_NEAR(xy.y(), 3.5, 1e-9) << "waits until start_time";
  w.people[0].poseAt(6.5, &xy, &yaw);
  EXPECT_NEAR(xy.y(), 2.0, 1e-9);
  w.people[0].poseAt(100, &xy, &yaw);
  EXPECT_NEAR(xy.y(), 0.5, 1e-9) << "once: stays at the end";
  const StereoCamera cam = StereoCamera::fromFov(64, 48, 1.0, 0.12);
  SimRobotParams rp;
  rp.walkers_yield = false;  // a walker that does not stop for the robot (SimRobotWalkers below)
  SimRobot r(w, cam, Eigen::Vector3d(2.5, 2.0, 0.0), rp);
  // The walker crosses y = 2 at x = 6 at t = 6.5 s, when the robot (0.5 m/s) gets there.
  r.setCommand(0.5, 0.0);
  double first = -1;
  for (int k = 0; k < 100; ++k) {  // t = 10 s
    r.step(0.1);
    if (first < 0 && r.contacts()) first = r.time();
  }
  EXPECT_EQ(r.contacts(), 1u) << "ran into the walker (or it into the robot)";
  EXPECT_GT(first, 5.5);
  EXPECT_LT(first, 7.0);
  EXPECT_EQ(r.lastContact().person, 0) << "the walker is person 0";
  EXPECT_NEAR(r.lastContact().t, first, 1e-9);
  EXPECT_NEAR(r.lastContact().robot.y(), 2.0, 1e-6);
  // Drive on to the far wall (x = 10): the second contact; pushing on does not count again.
  for (int k = 0; k < 200; ++k) r.step(0.1);
  EXPECT_EQ(r.contacts(), 2u);
  EXPECT_EQ(r.lastContact().person, -1) << "a wall";
  EXPECT_NEAR(r.lastContact().robot.x(), 10.0 - rp.robot_radius, 0.06);
  EXPECT_TRUE(r.bumped());
  r.setCommand(-0.5, 0.0);
  for (int k = 0; k < 10; ++k) r.step(0.1);
  r.setCommand(0.5, 0.0);
  for (int k = 0; k < 30; ++k) r.step(0.1);
  EXPECT_EQ(r.contacts(), 3u) << "backing off and touching again is a new contact";
}

// Walkers stop for the robot (~walkers_yield, default on): a walker on a line through a
// standing robot waits 0.3 m (walker_safety) before its disc would touch the robot's, walks
// on once the robot has backed away, and never touches it; with the rule off it walks into it.
World walkerWorld() { return roomWithWalker(6.0, 0.0); }

TEST(SimRobotWalkers, YieldRule) {
  const World w = walkerWorld();
  const Person& p = w.people[0];
  // At t = 2 s the walker is at (6, 3.5) walking toward -y; robot at (6, 2.58): the next
  // 0.1 s step brings it to 0.82 m, more than 0.25 + 0.25 + 0.3 = 0.8: it walks on.
  EXPECT_FALSE(walkerYields(p, 2.0, 0.1, Eigen::Vector2d(6, 2.58), 0.25, 0.3));
  EXPECT_TRUE(walkerYields(p, 2.0, 0.1, Eigen::Vector2d(6, 2.65), 0.25, 0.3));  // 0.75 m after
  // Walking away from a robot just behind it: no yield.
  EXPECT_FALSE(walkerYields(p, 2.0, 0.1, Eigen::Vector2d(6, 3.9), 0.25, 0.3));
  // Passing beside the robot 0.9 m off its line: no yield (0.98 m after the step); 0.6 m off:
  // yield (0.72 m after the step).
  EXPECT_FALSE(walkerYields(p, 2.0, 0.1, Eigen::Vector2d(6.9, 3.0), 0.25, 0.3));
  EXPECT_TRUE(walkerYields(p, 2.0, 0.1, Eigen::Vector2d(6.6, 3.0), 0.25, 0.3));
  // Standing (before its start time, or at the end of a `once` walk): never.
  Person q = p;
  q.start_time = 10;
  EXPECT_FALSE(walkerYields(q, 2.0, 0.1, Eigen::Vector2d(6, 5.0), 0.25, 0.3));
  EXPECT_FALSE(walkerYields(p, 50.0, 0.1, Eigen::Vector2d(6, 1.0), 0.25, 0.3));
}

TEST(SimRobotWalkers, WalkerWaitsForTheRobotThenWalksOn) {
  const StereoCamera cam = StereoCamera::fromFov(64, 48, 1.0, 0.12);
  for (const bool yield : {true, false}) {
    World w = walkerWorld();
    SimRobotParams rp;
    rp.walkers_yield = yield;
    SimRobot r(w, cam, Eigen::Vector3d(6.0, 2.0, 0.0), rp);  // standing on the walker's line
    double closest = 1e9;
    Eigen::Vector2d xy;
    double yaw;
    for (int k = 0; k < 100; ++k) {  // 10 s standing
      r.step(0.1);
      w.people[0].poseAt(r.time(), &xy, &yaw);
      closest = std::min(closest, (xy - r.base().truePose().head<2>()).norm());
    }
    if (!yield) {
      EXPECT_EQ(r.contacts(), 1u) << "without the rule the walker walks into the robot";
      continue;
    }
    EXPECT_EQ(r.contacts(), 0u);
    EXPECT_GE(closest, 0.8 - 1e-9) << "stopped walker_safety or more from the robot's disc";
    EXPECT_LE(closest, 0.9 + 1e-9) << "... within one 0.1 m step of it";
    EXPECT_NEAR(xy.y(), 2.0 + closest, 1e-9) << "still waiting on its line";
    EXPECT_GT(w.people[0].waited, 5.0);
    // The robot backs off the line (+x): the walker walks on to its end (6, 0.5).
    r.setCommand(0.5, 0.0);
    for (int k = 0; k < 20; ++k) r.step(0.1);
    r.setCommand(0.0, 0.0);
    for (int k = 0; k < 60; ++k) r.step(0.1);
    w.people[0].poseAt(r.time(), &xy, &yaw);
    EXPECT_NEAR(xy.y(), 0.5, 1e-9);
    EXPECT_EQ(r.contacts(), 0u);
  }
}

// A walk given to a standing person (/sim/walk_person): out along the path at `speed`, stands
// `wait` s at its end, walks back and faces its original direction again.
TEST(SimPersonWalk, OutWaitBackHome) {
  World w = roomWithWalker(6.0, 0.0);
  Person& p = w.people[0];
  EXPECT_THROW(p.startWalk(0, {{5, 5}}, 0.8, 6), std::invalid_argument) << "a walker";
  Person s;
  s.position = Eigen::Vector2d(2, 1);
  s.yaw = 0.5;
  EXPECT_THROW(s.startWalk(0, {}, 0.8, 6), std::invalid_argument);
  EXPECT_THROW(s.startWalk(0, {{2, 3}}, 0.0, 6), std::invalid_argument);
  EXPECT_FALSE(s.walking(0));
  // At t = 10: (2, 1) -> (2, 3) -> (4, 3), 4 m at 0.5 m/s = 8 s, stands 6 s, 8 s back.
  s.startWalk(10, {{2, 3}, {4, 3}}, 0.5, 6);
  Eigen::Vector2d xy;
  double yaw;
  const auto at = [&](double t) {
    s.poseAt(t, &xy, &yaw);
    return xy;
  };
  EXPECT_NEAR((at(10) - Eigen::Vector2d(2, 1)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(12) - Eigen::Vector2d(2, 2)).norm(), 0, 1e-9);
  EXPECT_NEAR(yaw, M_PI / 2, 1e-9) << "faces where it walks";
  EXPECT_NEAR((at(16) - Eigen::Vector2d(3, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(18.5) - Eigen::Vector2d(4, 3)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(23.9) - Eigen::Vector2d(4, 3)).norm(), 0, 1e-9) << "stands 6 s";
  EXPECT_NEAR(yaw, 0, 1e-9);
  EXPECT_TRUE(s.walking(23.9));
  EXPECT_NEAR((at(26) - Eigen::Vector2d(3, 3)).norm(), 0, 1e-9) << "walks back";
  EXPECT_NEAR(std::abs(yaw), M_PI, 1e-9);
  EXPECT_NEAR((at(29) - Eigen::Vector2d(2, 2.5)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(30.5) - Eigen::Vector2d(2, 1.75)).norm(), 0, 1e-9);
  EXPECT_TRUE(s.walking(31.9));
  EXPECT_NEAR((at(32) - Eigen::Vector2d(2, 1)).norm(), 0, 1e-9) << "home after 8 + 6 + 8 s";
  EXPECT_NEAR(yaw, 0.5, 1e-12) << "faces its original direction again";
  EXPECT_FALSE(s.walking(32));
  // wait 0: stays at the end for good.
  s.startWalk(40, {{2, 2}}, 1.0, 0);
  EXPECT_NEAR((at(1000) - Eigen::Vector2d(2, 2)).norm(), 0, 1e-9);
  EXPECT_TRUE(s.walking(1000));
  // A new walk while away: from where it is, and back home via there.
  s.startWalk(1000, {{3, 2}}, 1.0, 1);
  EXPECT_NEAR((at(1000.5) - Eigen::Vector2d(2.5, 2)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(1003) - Eigen::Vector2d(2, 2)).norm(), 0, 1e-9);
  EXPECT_NEAR((at(1004) - Eigen::Vector2d(2, 1)).norm(), 0, 1e-9);
}

// A person sent in front of a standing robot stops walker_safety short of its disc (it yields),
// never touches it, and walks on to its goal and home once the robot has moved away.
TEST(SimPersonWalk, StepsInFrontAndYields) {
  const StereoCamera cam = StereoCamera::fromFov(64, 48, 1.0, 0.12);
  World w;
  w.max_x = 10;
  w.max_y = 6;
  Person s;
  s.position = Eigen::Vector2d(4, 5);
  s.yaw = -M_PI / 2;
  w.people.push_back(s);
  SimRobot r(w, cam, Eigen::Vector3d(4.0, 2.0, 0.0), SimRobotParams());
  // Sent to (4, 1.5), through the robot (it would walk into it without yielding).
  w.people[0].startWalk(0, {{4, 1.5}}, 0.8, 2);
  double closest = 1e9;
  Eigen::Vector2d xy;
  double yaw;
  for (int k = 0; k < 100; ++k) {  // 10 s
    r.step(0.1);
    w.people[0].poseAt(r.time(), &xy, &yaw);
    closest = std::min(closest, (xy - r.base().truePose().head<2>()).norm());
  }
  EXPECT_EQ(r.contacts(), 0u);
  EXPECT_GE(closest, 0.8 - 1e-9) << "stopped walker_safety or more from the robot's disc";
  EXPECT_LE(closest, 0.9 + 1e-9);
  EXPECT_GT(w.people[0].waited, 5.0);
  // The robot drives off along +x: the person reaches its goal, waits 2 s and walks home.
  r.setCommand(0.5, 0.0);
  for (int k = 0; k < 40; ++k) r.step(0.1);
  r.setCommand(0.0, 0.0);
  bool reached = false;
  for (int k = 0; k < 150; ++k) {
    r.step(0.1);
    w.people[0].poseAt(r.time(), &xy, &yaw);
    reached = reached || (xy - Eigen::Vector2d(4, 1.5)).norm() < 1e-9;
  }
  EXPECT_TRUE(reached);
  EXPECT_NEAR((xy - Eigen::Vector2d(4, 5)).norm(), 0, 1e-9) << "back home";
  EXPECT_NEAR(yaw, -M_PI / 2, 1e-12);
  EXPECT_EQ(r.contacts(), 0u);
}

}  // namespace
}  // namespace sim
}  // namespace sigma
