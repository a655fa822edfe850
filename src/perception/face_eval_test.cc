// CI case of the face evaluation: a small seeded set of reception frames (SGBM stereo depth),
// thresholds a little below the 500-frame numbers of docs/perception.md.
#include "perception/face_eval.h"
#include "perception/people_eval.h"

#include <gtest/gtest.h>

namespace sigma {
namespace perception {
namespace {

TEST(FaceEval, SkinDetectorOnSeededReceptionFrames) {
  FaceEvalOptions o;
  o.world = std::string(SIGMA_SOURCE_DIR) + "/worlds/reception.yaml";
  o.frames = 60;
  o.seed = 7;
  o.min_distance = 1.0;
  o.max_distance = 3.0;
  const FaceEvalResult r = evaluateFaces(o);
  std::cout << r.json(o) << std::endl;
  EXPECT_EQ(r.frames, 60);
  EXPECT_GT(r.targets, 30);
  EXPECT_GE(r.precision, 0.9);
  EXPECT_GE(r.recall_1_3m, 0.8);
  EXPECT_LE(r.position_error_m, 0.15);
}

TEST(FaceEval, BadMethodAndWorld) {
  FaceEvalOptions o;
  o.world = std::string(SIGMA_SOURCE_DIR) + "/worlds/reception.yaml";
  o.method = "eigenfaces";
  EXPECT_THROW(evaluateFaces(o), std::runtime_error);
  o.method = "skin";
  o.world = "/nonexistent.yaml";
  EXPECT_THROW(evaluateFaces(o), std::runtime_error);
}

}  // namespace
}  // namespace perception
}  // namespace sigma

namespace sigma {
namespace perception {
namespace {

// The people map after a seeded tour of reception: every group within 0.5 m of a cluster, no
// cluster on a wall or a piece of furniture.
TEST(PeopleMapEval, ReceptionTourFindsEveryGroup) {
  PeopleEvalOptions o;
  o.world = std::string(SIGMA_SOURCE_DIR) + "/worlds/reception.yaml";
  o.seed = 4;
  o.headings = 24;
  const PeopleEvalResult r = evaluatePeopleMap(o);
  std::cout << r.json(o) << std::endl;
  EXPECT_EQ(r.groups, 4);
  EXPECT_LE(r.max_group_error_m, 0.5);
  EXPECT_EQ(r.clusters_on_obstacles, 0);
  EXPECT_LE(r.clusters, 9);  // the 4 groups + the 2 walkers' tracks, split at most in two
}

}  // namespace
}  // namespace perception
}  // namespace sigma
