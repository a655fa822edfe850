// face_eval: scores the face detector on seeded simulator frames with true face boxes and
// prints one JSON line (perception/face_eval.h explains the frames and the measures).
//   rosrun sigma_robot face_eval --world reception --frames 500 --seed 1 [--method skin|cascade]
// Options: --min-dist 1 --max-dist 4 [m]  --distractors 0.2  --true-depth (renderer depth
//   instead of SGBM stereo)  --noise 2  --skin-model YAML  --skin-threshold P  --area-sigma F
//   --area-ratio F --depth-sigma M  --min-score S  --no-height-prior  --thesis (literal
//   Appendix A priors: area N(A_m, 0.35 A_m), depth N(2, 0.5), plain mean depth, no height
//   prior)  --depth-trim Q  --split-area-ratio R (0 = off)  --head-rows F  --cascade FILE  --min-neighbors N  --dump DIR (debug
//   images of the first 40 frames and of every missed target: detections green, true faces cyan)
#include <cstdlib>
#include <iostream>
#include <string>

#include <ros/package.h>

#include "common/cli_args.h"
#include "perception/face_eval.h"

namespace sp = sigma::perception;

namespace {
std::string resolveWorld(const std::string& w) {
  if (w.find('/') != std::string::npos || (w.size() > 5 && w.substr(w.size() - 5) == ".yaml"))
    return w;
  const std::string pkg = ros::package::getPath("sigma_robot");
  if (pkg.empty()) throw std::runtime_error("cannot find package sigma_robot to resolve world '" + w + "'");
  return pkg + "/worlds/" + w + ".yaml";
}
double num(const std::string& flag, const std::string& s) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0') throw std::invalid_argument(flag + " expects a number, got '" + s + "'");
  return v;
}
}  // namespace

int main(int argc, char** argv) {
  sp::FaceEvalOptions o;
  std::string world = "reception";
  try {
    for (sigma::ArgCursor a(argc, argv); a.next();) {
      const std::string f = a.flag();
      if (f == "--world") world = a.value();
      else if (f == "--frames") o.frames = static_cast<int>(num(f, a.value()));
      else if (f == "--seed") o.seed = static_cast<unsigned>(num(f, a.value()));
      else if (f == "--method") o.method = a.value();
      else if (f == "--min-dist") o.min_distance = num(f, a.value());
      else if (f == "--max-dist") o.max_distance = num(f, a.value());
      else if (f == "--distractors") o.distractor_share = num(f, a.value());
      else if (f == "--true-depth") o.stereo = false;
      else if (f == "--noise") o.pixel_noise = num(f, a.value());
      else if (f == "--skin-model") o.skin.skin = sp::loadSkinModel(a.value());
      else if (f == "--skin-threshold") o.skin.skin_threshold = num(f, a.value());
      else if (f == "--area-sigma") o.skin.area_sigma = num(f, a.value());
      else if (f == "--area-ratio") o.skin.area_ratio = num(f, a.value());
      else if (f == "--no-height-prior") o.height_prior = false;
      else if (f == "--depth-trim") o.skin.depth_trim = num(f, a.value());
      else if (f == "--split-area-ratio") o.skin.split_area_ratio = num(f, a.value());
      else if (f == "--head-rows") o.skin.head_rows_ratio = num(f, a.value());
      else if (f == "--thesis") {  // the literal Appendix A priors
        o.skin.area_ratio = 1.0;
        o.skin.area_sigma = 0.35;
        o.skin.depth_sigma = 0.5;
        o.skin.depth_trim = 0;
        o.skin.split_area_ratio = 0;
        o.height_prior = false;
      }
      else if (f == "--depth-sigma") o.skin.depth_sigma = num(f, a.value());
      else if (f == "--min-score") o.skin.min_score = num(f, a.value());
      else if (f == "--cascade") o.cascade.file = a.value();
      else if (f == "--min-neighbors") o.cascade.min_neighbors = static_cast<int>(num(f, a.value()));
      else if (f == "--dump") o.dump_dir = a.value();
      else if (f == "-h" || f == "--help") {
        std::cerr << "usage: face_eval --world NAME|FILE --frames N --seed S [--method skin|cascade] ...\n"
                     "(options: src/perception/tools/face_eval_main.cc, docs/perception.md)\n";
        return 0;
      } else {
        throw std::invalid_argument("unknown option " + f);
      }
    }
    if (o.frames < 1) throw std::invalid_argument("--frames must be >= 1");
    o.world = resolveWorld(world);
    const sp::FaceEvalResult r = sp::evaluateFaces(o);
    std::cout << r.json(o) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "face_eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
