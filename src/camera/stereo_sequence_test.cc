#include "camera/stereo_sequence.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace fs = std::filesystem;

namespace sigma {
namespace {

class StereoSequenceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() /
            ("sigma_seq_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Image k of side s: 32x24 grey, constant value 10 + k (left) / 100 + k (right).
  static void writeImage(const fs::path& p, int k, int side, int width = 32) {
    fs::create_directories(p.parent_path());
    cv::Mat img(24, width, CV_8UC1, cv::Scalar(side == 0 ? 10 + k : 100 + k));
    ASSERT_TRUE(cv::imwrite(p.string(), img)) << p;
  }
  static void writeText(const fs::path& p, const std::string& text) {
    fs::create_directories(p.parent_path());
    std::ofstream(p) << text;
  }
  void expectError(const std::string& needle) {
    try {
      StereoSequence seq(root_.string());
      ADD_FAILURE() << "no error, expected one containing '" << needle << "'";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
  fs::path root_;
};

TEST_F(StereoSequenceTest, LeftRightWithTimesInNaturalOrder) {
  std::string times;
  for (int k = 1; k <= 12; ++k) {  // img1 .. img12: lexical order would put img10 after img1
    writeImage(root_ / "left" / ("img" + std::to_string(k) + ".png"), k, 0);
    writeImage(root_ / "right" / ("img" + std::to_string(k) + ".png"), k, 1);
    times += std::to_string(5.0 + 0.25 * k) + "\n";
  }
  writeText(root_ / "times.txt", "# t [s]\n" + times);
  StereoSequence seq(root_.string());
  EXPECT_EQ(seq.layout(), "left_right");
  EXPECT_TRUE(seq.hasTimes());
  ASSERT_EQ(seq.size(), 12u);
  EXPECT_DOUBLE_EQ(seq.item(9).time, 5.0 + 0.25 * 10);
  EXPECT_EQ(fs::path(seq.item(9).left).filename(), "img10.png");
  cv::Mat l, r;
  seq.read(9, true, &l, &r);
  ASSERT_EQ(l.type(), CV_8UC1);
  EXPECT_EQ(l.at<uint8_t>(3, 4), 20);
  EXPECT_EQ(r.at<uint8_t>(20, 30), 110);
  seq.read(1, false, &l, &r);
  ASSERT_EQ(l.type(), CV_8UC3);
  EXPECT_EQ(l.at<cv::Vec3b>(0, 0)[1], 12);
  EXPECT_THROW(seq.read(12, true, &l, &r), std::out_of_range);
}

TEST_F(StereoSequenceTest, LeftRightWithoutTimesGets15Hz) {
  for (int k = 0; k < 3; ++k) {
    writeImage(root_ / "left" / ("l" + std::to_string(k) + ".jpg"), k, 0);
    writeImage(root_ / "right" / ("r" + std::to_string(k) + ".jpg"), k, 1);
  }
  writeText(root_ / "left" / "notes.txt", "not an image");
  StereoSequence seq(root_.string());
  EXPECT_FALSE(seq.hasTimes());
  ASSERT_EQ(seq.size(), 3u);
  EXPECT_DOUBLE_EQ(seq.item(2).time, 2.0 / 15.0);
}

TEST_F(StereoSequenceTest, KittiLayout) {
  for (int k = 0; k < 4; ++k) {
    char name[16];
    std::snprintf(name, sizeof(name), "%06d.png", k);
    writeImage(root_ / "image_0" / name, k, 0);
    writeImage(root_ / "image_1" / name, k, 1);
  }
  writeText(root_ / "times.txt", "0.000000e+00\n1.036793e-01\n2.073586e-01\n3.110379e-01\n");
  StereoSequence seq(root_.string());
  EXPECT_EQ(seq.layout(), "kitti");
  ASSERT_EQ(seq.size(), 4u);
  EXPECT_DOUBLE_EQ(seq.item(3).time, 0.3110379);
  cv::Mat l, r;
  seq.read(3, true, &l, &r);
  EXPECT_EQ(l.at<uint8_t>(0, 0), 13);
  EXPECT_EQ(r.at<uint8_t>(0, 0), 103);
}

TEST_F(StereoSequenceTest, EurocLayoutFromFileNamesAndCsv) {
  const int64_t ns[3] = {1403636579763555584, 1403636579813555456, 1403636579863555584};
  for (int k = 0; k < 3; ++k) {
    writeImage(root_ / "mav0/cam0/data" / (std::to_string(ns[k]) + ".png"), k, 0);
    writeImage(root_ / "mav0/cam1/data" / (std::to_string(ns[k]) + ".png"), k, 1);
  }
  {
    StereoSequence seq(root_.string());
    EXPECT_EQ(seq.layout(), "euroc");
    EXPECT_TRUE(seq.hasTimes());
    ASSERT_EQ(seq.size(), 3u);
    EXPECT_NEAR(seq.item(1).time, 1403636579.813555456, 1e-6);
    cv::Mat l, r;
    seq.read(2, true, &l, &r);
    EXPECT_EQ(l.at<uint8_t>(0, 0), 12);
    EXPECT_EQ(r.at<uint8_t>(0, 0), 102);
  }
  // data.csv decides which files belong to the sequence; also works from inside mav0/.
  writeText(root_ / "mav0/cam0/data.csv",
            "#timestamp [ns],filename\n" + std::to_string(ns[0]) + "," + std::to_string(ns[0]) +
                ".png\n" + std::to_string(ns[2]) + "," + std::to_string(ns[2]) + ".png\n");
  writeText(root_ / "mav0/cam1/data.csv",
            "#timestamp [ns],filename\r\n" + std::to_string(ns[0]) + "," + std::to_string(ns[0]) +
                ".png\r\n" + std::to_string(ns[2]) + "," + std::to_string(ns[2]) + ".png\r\n");
  StereoSequence seq((root_ / "mav0").string());
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_NEAR(seq.item(1).time, 1403636579.863555584, 1e-6);
}

TEST_F(StereoSequenceTest, MissingAndUnknownFoldersAreNamed) {
  try {
    StereoSequence seq((root_ / "nope").string());
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find((root_ / "nope").string() + " does not exist"),
              std::string::npos) << e.what();
  }
  writeText(root_ / "readme.txt", "x");
  expectError(root_.string() + " has no stereo layout");
  fs::create_directories(root_ / "left");
  expectError("has left/ but no right/");
  fs::create_directories(root_ / "right");
  expectError("folder " + (root_ / "left").string() + " has no images");
}

TEST_F(StereoSequenceTest, CountMismatchIsNamed) {
  for (int k = 0; k < 3; ++k) writeImage(root_ / "left" / (std::to_string(k) + ".png"), k, 0);
  for (int k = 0; k < 2; ++k) writeImage(root_ / "right" / (std::to_string(k) + ".png"), k, 1);
  expectError("left/right image counts differ: " + (root_ / "left").string() + " has 3, " +
              (root_ / "right").string() + " has 2");
}

TEST_F(StereoSequenceTest, BadTimesFilesAreNamed) {
  for (int k = 0; k < 3; ++k) {
    writeImage(root_ / "left" / (std::to_string(k) + ".png"), k, 0);
    writeImage(root_ / "right" / (std::to_string(k) + ".png"), k, 1);
  }
  const std::string times = (root_ / "times.txt").string();
  writeText(times, "0.1\n0.2\n");
  expectError(times + " has 2 times for 3 image pairs");
  writeText(times, "0.1\n0.3\n0.2\n");
  expectError(times + " line 3: time 0.2 is not after the previous 0.3");
  writeText(times, "0.1\nabc\n0.3\n");
  expectError(times + " line 2: 'abc' is not one time in seconds");
}

TEST_F(StereoSequenceTest, EurocMismatchesAreNamed) {
  writeImage(root_ / "mav0/cam0/data/100.png", 0, 0);
  writeImage(root_ / "mav0/cam0/data/200.png", 1, 0);
  writeImage(root_ / "mav0/cam1/data/100.png", 0, 1);
  expectError("left/right image counts differ: " + (root_ / "mav0/cam0").string() + " has 2");
  writeImage(root_ / "mav0/cam1/data/201.png", 1, 1);
  expectError("EuRoC left image " + (root_ / "mav0/cam0/data/200.png").string() +
              " has no right image with timestamp 200 ns");
  writeImage(root_ / "mav0/cam1/data/frame.png", 1, 1);
  expectError("EuRoC image " + (root_ / "mav0/cam1/data/frame.png").string() + " is not named");
}

TEST_F(StereoSequenceTest, UnreadableAndMismatchedImagesAreNamed) {
  writeImage(root_ / "left/0.png", 0, 0);
  writeImage(root_ / "right/0.png", 0, 1, 40);  // wider than the left one
  writeImage(root_ / "left/1.png", 1, 0);
  writeText(root_ / "right/1.png", "this is not a PNG");
  StereoSequence seq(root_.string());
  cv::Mat l, r;
  try {
    seq.read(0, true, &l, &r);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("0.png is 32x24, " + (root_ / "right/0.png").string() +
                                         " is 40x24"),
              std::string::npos) << e.what();
  }
  try {
    seq.read(1, true, &l, &r);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot read image " + (root_ / "right/1.png").string());
  }
}

TEST(NaturalLess, DigitRunsCompareAsNumbers) {
  EXPECT_TRUE(naturalLess("img2.png", "img10.png"));
  EXPECT_FALSE(naturalLess("img10.png", "img2.png"));
  EXPECT_TRUE(naturalLess("000009.png", "000010.png"));
  EXPECT_TRUE(naturalLess("a.png", "b.png"));
  EXPECT_FALSE(naturalLess("x1.png", "x1.png"));
}

}  // namespace
}  // namespace sigma
