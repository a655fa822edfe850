// Stereo render rate of the simulator (one core): renders stereo pairs (with noise, 8-bit
// output, as sim_record does) at poses spread over a world and prints one JSON line per
// resolution (wall-clock and CPU-time rates; the CPU rate is the one-core figure on a
// loaded machine).   sim_render_bench [WORLD.yaml] [PAIRS]   (default: <pkg>/worlds/office.yaml, 300)
#include <chrono>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <string>

#include "common/pose.h"
#include "sim/stereo_renderer.h"

int main(int argc, char** argv) {
  using namespace sigma;
  using namespace sigma::sim;
  const std::string path =
      argc > 1 ? argv[1] : std::string(SIGMA_SOURCE_DIR) + "/worlds/office.yaml";
  const int pairs = argc > 2 ? std::atoi(argv[2]) : 300;
  try {
    const World world = loadWorld(path);
    const int sizes[2][2] = {{320, 240}, {640, 480}};
    for (const auto& s : sizes) {
      const StereoCamera cam = StereoCamera::fromFov(s[0], s[1], 66 * M_PI / 180, 0.12);
      StereoRenderer r(world, cam);
      cv::Mat L, R, D;
      // Poses on a circle in room A (looking around at walls, floor and furniture).
      auto pose = [&](int k) {
        const double a = 2 * M_PI * k / 97.0;
        Eigen::Isometry3d T = poseFromXYYaw(8 + 3 * std::cos(a), 5 + 2.5 * std::sin(a), 1.7 * a);
        Eigen::Isometry3d C = Eigen::Isometry3d::Identity();
        C.linear() = baseToOptical();
        C.translation() = Eigen::Vector3d(0.1, 0, 1.0);
        return T * C;
      };
      for (int k = 0; k < 10; ++k) r.render(pose(k), 0.1 * k, &L, &R, &D);  // warm-up
      const auto t0 = std::chrono::steady_clock::now();
      const std::clock_t c0 = std::clock();
      for (int k = 0; k < pairs; ++k) r.render(pose(k), 0.1 * k, &L, &R, nullptr);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      std::printf("{\"bench\": \"sim_render\", \"world\": \"%s\", \"width\": %d, \"height\": %d, "
                  "\"pairs\": %d, \"seconds\": %.3f, \"pairs_per_s\": %.1f, \"cpu_seconds\": %.3f, "
                  "\"pairs_per_cpu_s\": %.1f, \"quads\": %zu}\n",
                  world.name.c_str(), s[0], s[1], pairs, sec, pairs / sec, cpu, pairs / cpu,
                  world.quads.size());
      std::fflush(stdout);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sim_render_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
