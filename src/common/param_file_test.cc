#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/param_file.h"

namespace sigma {
namespace {

struct P {
  double speed = 1;
  int count = 2;
  bool on = false;
};

std::string writeFile(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / ("sigma_params_" + name)).string();
  std::ofstream(path) << text;
  return path;
}

TEST(ParamFile, AppliesItsSectionAndSkipsOthers) {
  P p;
  ParamTable t("visual_odometry");
  t.add("max_speed", &p.speed).add("count", &p.count).add("on", &p.on);
  const std::string f = writeFile("ok.yaml",
      "visual_odometry:\n  max_speed: 30.5\n  count: 7\n  on: true\nsift_stereo:\n  other: 1\n");
  EXPECT_EQ(applyParamFile(f, {&t}), 3);
  EXPECT_DOUBLE_EQ(p.speed, 30.5);
  EXPECT_EQ(p.count, 7);
  EXPECT_TRUE(p.on);
}

TEST(ParamFile, UnknownKeyAndBadValueNameFileAndKey) {
  P p;
  ParamTable t("visual_odometry");
  t.add("max_speed", &p.speed).add("count", &p.count);
  const std::string f1 = writeFile("unknown.yaml", "visual_odometry:\n  max_sped: 3\n");
  try {
    applyParamFile(f1, {&t});
    FAIL() << "unknown key accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(f1), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("visual_odometry/max_sped: unknown parameter"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("max_speed"), std::string::npos) << e.what();
  }
  const std::string f2 = writeFile("bad.yaml", "visual_odometry:\n  count: 2.5\n");
  try {
    applyParamFile(f2, {&t});
    FAIL() << "2.5 accepted as an integer";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'2.5' is not an integer"), std::string::npos) << e.what();
  }
  EXPECT_EQ(p.count, 2);
  EXPECT_THROW(applyParamFile("/nonexistent/x.yaml", {&t}), std::runtime_error);
  const std::string f3 = writeFile("list.yaml", "- 1\n- 2\n");
  EXPECT_THROW(applyParamFile(f3, {&t}), std::runtime_error);
}

}  // namespace
}  // namespace sigma
