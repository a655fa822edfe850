// Software stereo renderer for simulator worlds: rasterises the world's textured quads with a
// z-buffer, exact per-pixel ray/plane intersection (perspective-correct texture coordinates)
// and bilinear lookup in a mip level chosen from the pixel footprint. Produces rectified
// 8-bit grey left/right images and the true left depth. Single-threaded.
#pragma once
#include <memory>

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include "common/stereo_camera.h"
#include "sim/world.h"

namespace sigma {
namespace sim {

struct RenderOptions {
  double pixel_noise_sigma = 2.0;  // std of additive Gaussian pixel noise [grey levels]
  double blur_px = 0;              // horizontal motion blur length [px] (0 = none)
  double gain = 1.0;               // illumination gain (multiplies intensities)
  double near_clip = 0.05;         // [m]
  double background = 40;          // grey level where nothing is hit
  unsigned seed = 0;               // noise seed (noise is a function of seed, t and the side)
};

class StereoRenderer {
 public:
  // `world` must outlive the renderer.
  StereoRenderer(const World& world, const StereoCamera& cam, const RenderOptions& opt = {});
  ~StereoRenderer();
  StereoRenderer(const StereoRenderer&) = delete;
  StereoRenderer& operator=(const StereoRenderer&) = delete;

  // T_world_cam = pose of the LEFT camera optical frame (x right, y down, z forward) in the
  // world frame (z up). Outputs 8-bit grey rectified images (CV_8UC1) and optionally the true
  // left depth (CV_32FC1, metres along optical z, 0 where nothing is hit). t = sim time
  // (people move). Optionally also the left view in colour (CV_8UC3 BGR): each surface in its
  // Quad hue/saturation (grey by default; clothing), skin texels (faces, hands) in the quad's
  // skin colour. Any output pointer may be null.
  void render(const Eigen::Isometry3d& T_world_cam, double t, cv::Mat* left, cv::Mat* right,
              cv::Mat* left_depth = nullptr, cv::Mat* left_color = nullptr);

  // One view without noise/blur/gain (for tests and tools): intensity as CV_32FC1 in grey
  // levels before quantisation and depth CV_32FC1.
  void renderView(const Eigen::Isometry3d& T_world_cam, double t, cv::Mat* intensity,
                  cv::Mat* depth);

  // Options may change between frames (e.g. blur from the current turn rate, gain steps).
  void setOptions(const RenderOptions& opt);
  const RenderOptions& options() const;
  const StereoCamera& camera() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sim
}  // namespace sigma
