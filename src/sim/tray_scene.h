// Simulated food-tray camera (thesis §2.6): a downward camera over a matte black tray with
// food items; hands pass over it and people take items on a schedule. ROS-free; scene files
// in worlds/tray_*.yaml (format below, docs/sim.md).
//
//   size: [160, 120]           image size [px]
//   tray_grey: 15              the tray's grey level
//   noise: 2.0                 pixel noise std
//   items:                     filled ellipses: centre and half axes [px], HSV colour (deg, 0-1, 0-1)
//     - {center: [40, 40], axes: [22, 22], color: [30, 0.6, 0.8]}
//   hands: [5.0]               times [s] a hand passes over the tray without taking anything
//   takes:                     a hand reaches in and item `item` is gone from `time` on
//     - {time: 9.0, item: 0}
// A hand is a skin-coloured ellipse with an arm, in view for `hand_duration` (2 s) centred on
// its time, crossing the tray from the bottom edge to the item (or the centre) and back.
#pragma once
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace sigma {
namespace sim {

struct TrayItem {
  cv::Point center;
  cv::Size axes;
  double hue = 30, saturation = 0.6, value = 0.8;
};

struct TrayTake {
  double time = 0;
  int item = 0;
};

struct TrayScene {
  cv::Size size{160, 120};
  int tray_grey = 15;
  double noise = 2.0;
  double hand_duration = 2.0;
  std::vector<TrayItem> items;
  std::vector<double> hands;
  std::vector<TrayTake> takes;

  // The BGR image at time t (noise seeded by seed and t).
  cv::Mat render(double t, unsigned seed = 0) const;
  // Share of item pixels at time t without hands (the true food level).
  double foodShare(double t) const;
};

// Throws std::runtime_error("<file>:<line>: <what>").
TrayScene loadTrayScene(const std::string& yaml_path);

}  // namespace sim
}  // namespace sigma
