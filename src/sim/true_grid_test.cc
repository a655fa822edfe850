// True occupancy grid: walls and boxes occupied, doors and rooms free, map_server files.
#include "sim/true_grid.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace sigma {
namespace sim {
namespace {

TEST(TrueGrid, OfficeWallsDoorsAndFurniture) {
  const World w = loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/office.yaml");
  const TrueGrid g = trueGrid(w, 0.15);
  EXPECT_EQ(g.width, static_cast<int>(std::ceil(18.6 / 0.15 - 1e-9)));
  EXPECT_EQ(g.height, static_cast<int>(std::ceil(20.2 / 0.15 - 1e-9)));
  auto occ = [&](double x, double y) {
    int cx, cy;
    EXPECT_TRUE(g.cellOf(x, y, &cx, &cy)) << x << "," << y;
    return g.at(cx, cy);
  };
  EXPECT_EQ(occ(8, 5), 0);          // room A centre
  EXPECT_EQ(occ(8, 10), 0);         // the door between the rooms
  EXPECT_EQ(occ(16, 5), 0);         // door to the corridor
  EXPECT_EQ(occ(17.2, 12), 0);      // corridor
  EXPECT_EQ(occ(4, 10), 100);       // wall between the rooms
  EXPECT_EQ(occ(16, 8), 100);       // corridor wall
  EXPECT_EQ(occ(0.0, 3), 100);      // outer wall
  EXPECT_EQ(occ(2.5, 5), 100);      // table in room A
  EXPECT_EQ(occ(8.0, 0.4), 100);    // cabinet
  // Every cell along the wall y = 10 between x = 0.2 and 7.3 is occupied (no gaps).
  int cy, cx;
  g.cellOf(0, 10, &cx, &cy);
  for (double x = 0.2; x < 7.3; x += 0.15) EXPECT_EQ(occ(x, 10.0), 100) << x;
  size_t occupied = 0;
  for (signed char c : g.cells) occupied += c == 100;
  // walls: about (2 * 18.4 + 3 * 20 + 16) m long, 1-2 cells thick, plus furniture
  EXPECT_GT(occupied, 112.8 / 0.15);
  EXPECT_LT(occupied, 3 * 112.8 / 0.15);
}

TEST(TrueGrid, WritesMapServerFiles) {
  World w = loadWorld(std::string(SIGMA_SOURCE_DIR) + "/worlds/reception.yaml");
  const TrueGrid g = trueGrid(w, 0.3);
  char tmpl[] = "/tmp/true_grid_test_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  writeMapServer(g, dir + "/hall");
  std::ifstream y(dir + "/hall.yaml");
  std::stringstream ys;
  ys << y.rdbuf();
  EXPECT_NE(ys.str().find("image: hall.pgm\n"), std::string::npos) << ys.str();
  EXPECT_NE(ys.str().find("resolution: 0.3\n"), std::string::npos) << ys.str();
  EXPECT_NE(ys.str().find("origin: [-0.1, -0.1, 0.0]\n"), std::string::npos) << ys.str();
  std::ifstream p(dir + "/hall.pgm", std::ios::binary);
  std::string magic, comment;
  p >> magic;
  std::getline(p, comment);
  std::getline(p, comment);
  int W, H, maxv;
  p >> W >> H >> maxv;
  p.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(W, g.width);
  EXPECT_EQ(H, g.height);
  std::vector<unsigned char> px(static_cast<size_t>(W) * H);
  p.read(reinterpret_cast<char*>(px.data()), px.size());
  ASSERT_TRUE(p.good());
  // Top-left pixel = lowest x, highest y: the corner of the outer walls.
  EXPECT_EQ(px[0], 0);
  // The hall centre (7, 6) is free: column 7.1/0.3, row from the top.
  const int col = static_cast<int>((7.0 + 0.1) / 0.3), row = H - 1 - static_cast<int>((6.0 + 0.1) / 0.3);
  EXPECT_EQ(px[static_cast<size_t>(row) * W + col], 254);
}

}  // namespace
}  // namespace sim
}  // namespace sigma
