// nav_train_floor: trains the floor disparity model (src/nav/floor_model.h, thesis §B.2.1) on
// simulator views: at `--poses` seeded random free poses of a world, the head sweeps
// `--tilts` tilts from --tilt-min to --tilt-max; each view's StereoSGBM disparity (the same
// computeDisparity the navigator runs) is sampled on the pixels whose true depth puts them on
// the floor (|z| < 2 cm in the world). Writes the YAML model atomically.
//   nav_train_floor --world worlds/office.yaml --out models/floor_sim.yaml
//                   [--poses 12] [--tilts 10] [--tilt-min 0] [--tilt-max 0.7] [--seed 1]
//                   [--resolution 320x240] [--basis sincos|line]
//                   [--estimator moments|robust]
// --basis line is the thesis' line in the tilt; sincos (default) the exact pinhole form.
// --estimator robust: median and MAD per row and tilt instead of mean and std (weakly
// textured floors, e.g. reception's stone: SGBM's outliers no longer widen the Gaussian).
// --sigma-scale k: the fitted std lines times k (a wider floor band: fewer floor pixels lost
// to disparity noise, lower obstacles missed).
// --median 5: the held-out check cleans the mask as the navigator does (~mask_median).
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <opencv2/core.hpp>

#include "common/cli_args.h"
#include "nav/floor_model.h"
#include "nav/obstacle_view.h"
#include "sim/sim_robot.h"

using namespace sigma;

int main(int argc, char** argv) {
  std::string world_path, out, res = "320x240", basis = "sincos", estimator = "moments", check;
  double sigma_scale = 1.0;
  int poses = 12, tilts = 10, median = 5;
  double tilt_min = 0.0, tilt_max = 0.7;
  unsigned seed = 1;
  try {
    for (ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--world") world_path = a.value();
      else if (f == "--out") out = a.value();
      else if (f == "--poses") poses = std::stoi(a.value());
      else if (f == "--tilts") tilts = std::stoi(a.value());
      else if (f == "--tilt-min") tilt_min = std::stod(a.value());
      else if (f == "--tilt-max") tilt_max = std::stod(a.value());
      else if (f == "--seed") seed = std::stoul(a.value());
      else if (f == "--resolution") res = a.value();
      else if (f == "--basis") basis = a.value();
      else if (f == "--median") median = std::stoi(a.value());
      else if (f == "--estimator") estimator = a.value();
      else if (f == "--check") check = a.value();
      else if (f == "--sigma-scale") sigma_scale = std::stod(a.value());
      else a.positional({});
    }
    if (world_path.empty() || (out.empty() && check.empty()) || tilts < 2 || poses < 1)
      throw std::invalid_argument("need --world and --out (or --check MODEL), --tilts >= 2, --poses >= 1");
    int w, h;
    if (std::sscanf(res.c_str(), "%dx%d", &w, &h) != 2) throw std::invalid_argument("bad --resolution " + res);
    const sim::World world = sim::loadWorld(world_path);
    const StereoCamera cam = StereoCamera::fromFov(w, h, 66 * M_PI / 180, 0.12);
    nav::FloorModelTrainer trainer(h, w);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> ux(world.min_x, world.max_x), uy(world.min_y, world.max_y),
        uyaw(-M_PI, M_PI);
    auto trueFloor = [&](sim::SimRobot& robot, const cv::Mat& depth) {
      const Eigen::Isometry3d T = robot.worldToLeftOptical();
      cv::Mat floor(h, w, CV_8U, cv::Scalar(0));
      for (int v = 0; v < h; ++v)
        for (int u = 0; u < w; ++u) {
          const float z = depth.at<float>(v, u);
          if (!(z > 0)) continue;
          const Eigen::Vector3d P = T * cam.triangulate(u, v, cam.fx * cam.baseline / z);
          if (std::abs(P.z()) < 0.02) floor.at<uint8_t>(v, u) = 255;
        }
      return floor;
    };
    int done = 0;
    for (int k = 0; check.empty() && k < poses; ++k) {
      Eigen::Vector3d q;
      // A pose with 1.5 m of free floor around it (the training views should see mostly floor).
      for (int tries = 0;; ++tries) {
        q = {ux(rng), uy(rng), uyaw(rng)};
        if (!world.collides(q.x(), q.y(), 1.5)) break;
        if (tries > 10000) throw std::runtime_error(world_path + ": no free 1.5 m disc found");
      }
      sim::SimRobotParams rp;
      sim::RenderOptions ro;
      ro.seed = seed + k;
      sim::SimRobot robot(world, cam, q, rp, ro);
      for (int t = 0; t < tilts; ++t) {
        const double tilt = tilt_min + (tilt_max - tilt_min) * t / (tilts - 1);
        robot.setTilt(tilt);
        cv::Mat l, r, depth, disp;
        robot.render(&l, &r, &depth);
        nav::computeDisparity(l, r, nav::DisparityParams(), &disp);
        trainer.addView(disp, trueFloor(robot, depth), robot.tilt());
        ++done;
      }
    }
    nav::FloorModel model;
    if (check.empty()) {
      model = trainer.fit(3, 20, basis, estimator);
      for (int i = 0; i < model.rows(); ++i) {
        model.row(i).sigma_slope *= sigma_scale;
        model.row(i).sigma_intercept *= sigma_scale;
      }
      model.camera = "simulator " + res + " hfov 66 deg baseline 0.12 m camera_z 1.0 m (" +
                   world.name + ", " + std::to_string(poses) + " poses, seed " + std::to_string(seed) + ")";
      model.write(out);
    } else {
      model = nav::FloorModel::read(check);  // only the held-out check below, on this world
      out = check;
    }
    int valid = 0;
    for (int i = 0; i < model.rows(); ++i) valid += model.row(i).valid;
    // Held-out check: other seeded poses (any free pose, obstacles in view), at intermediate
    // tilts; among pixels with a disparity: floor recall and non-floor (obstacle) recall.
    long floor_n = 0, floor_hit = 0, obst_n = 0, obst_hit = 0;
    std::mt19937 rng2(seed + 1000);
    for (int k = 0; k < 8; ++k) {
      Eigen::Vector3d q;
      do q = {ux(rng2), uy(rng2), uyaw(rng2)};
      while (world.collides(q.x(), q.y(), 0.4));
      sim::SimRobot robot(world, cam, q);
      robot.setTilt(tilt_min + (tilt_max - tilt_min) * (k + 0.5) / 8);
      cv::Mat l, r, depth, disp, mask;
      robot.render(&l, &r, &depth);
      nav::floorView(l, r, nav::DisparityParams(), model, robot.tilt(), median, &disp, &mask);
      const cv::Mat truth = trueFloor(robot, depth);
      for (int v = 0; v < h; ++v)
        for (int u = 64; u < w; ++u) {
          if (!(disp.at<float>(v, u) > 0)) continue;
          const bool f = truth.at<uint8_t>(v, u), m = mask.at<uint8_t>(v, u);
          if (f) {
            ++floor_n;
            floor_hit += m ? 1 : 0;
          } else {
            ++obst_n;
            obst_hit += m ? 0 : 1;
          }
        }
    }
    std::printf("{\"tool\": \"nav_train_floor\", \"basis\": \"%s\", \"estimator\": \"%s\", \"views\": %d, \"tilts\": %d, \"rows\": %d, "
                "\"trained_rows\": %d, \"heldout_floor_recall\": %.3f, "
                "\"heldout_obstacle_recall\": %.3f, \"median\": %d, \"out\": \"%s\"}\n", basis.c_str(), estimator.c_str(), done, trainer.tiltCount(),
                model.rows(), valid, floor_n ? double(floor_hit) / floor_n : 0.0,
                obst_n ? double(obst_hit) / obst_n : 0.0, median, out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "nav_train_floor: %s\n", e.what());
    return 1;
  }
  return 0;
}
