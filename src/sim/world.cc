#include "sim/world.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <yaml-cpp/yaml.h>

namespace sigma {
namespace sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  const int line = n.IsDefined() ? n.Mark().line + 1 : 0;
  throw std::runtime_error(file + ":" + std::to_string(line) + ": " + what);
}

// Parsing context: the file name for messages and the texture cache.
struct Loader {
  std::string file, dir;
  World* world = nullptr;
  std::map<std::string, int> cache;

  double num(const YAML::Node& parent, const std::string& key, double def, bool required = false,
             double lo = -1e9, double hi = 1e9) {
    const YAML::Node n = parent[key];
    if (!n) {
      if (required) fail(file, parent, "missing key '" + key + "'");
      return def;
    }
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(file, n, "key '" + key + "' must be a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(file, n, "key '" + key + "' = " + std::to_string(v) + " out of range [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

  std::vector<double> vec(const YAML::Node& parent, const std::string& key, size_t size,
                          bool required, std::vector<double> def = {}) {
    const YAML::Node n = parent[key];
    if (!n) {
      if (required) fail(file, parent, "missing key '" + key + "'");
      return def;
    }
    if (!n.IsSequence() || n.size() != size)
      fail(file, n, "key '" + key + "' must be a list of " + std::to_string(size) + " numbers");
    std::vector<double> out;
    for (const auto& e : n) {
      try {
        out.push_back(e.as<double>());
      } catch (const YAML::Exception&) {
        fail(file, e, "key '" + key + "' must be a list of numbers");
      }
      if (!std::isfinite(out.back())) fail(file, e, "key '" + key + "' has a non-finite value");
    }
    return out;
  }

  std::string str(const YAML::Node& parent, const std::string& key, const std::string& def) {
    const YAML::Node n = parent[key];
    if (!n) return def;
    if (!n.IsScalar()) fail(file, n, "key '" + key + "' must be a string");
    return n.as<std::string>();
  }

  // Loads (and caches) a texture; crop = [x0, y0, x1, y1] fractions, rotate in {0,90,180,270}.
  int texture(const YAML::Node& parent, const std::string& key, bool required) {
    const YAML::Node n = parent[key];
    if (!n) {
      if (required) fail(file, parent, "missing key '" + key + "'");
      return -1;
    }
    const std::string rel = str(parent, key, "");
    const std::vector<double> crop = vec(parent, "crop", 4, false, {0, 0, 1, 1});
    const int rot = static_cast<int>(num(parent, "rotate", 0));
    const bool flip = parent["flip"] ? parent["flip"].as<bool>() : false;
    if (rot % 90 != 0) fail(file, parent["rotate"], "key 'rotate' must be 0, 90, 180 or 270");
    if (crop[0] < 0 || crop[1] < 0 || crop[2] > 1 || crop[3] > 1 || crop[2] <= crop[0] ||
        crop[3] <= crop[1])
      fail(file, parent["crop"], "key 'crop' must be [x0, y0, x1, y1] with 0 <= x0 < x1 <= 1");
    std::ostringstream k;
    k << rel << "|" << crop[0] << "," << crop[1] << "," << crop[2] << "," << crop[3] << "|"
      << rot << "|" << flip;
    auto it = cache.find(k.str());
    if (it != cache.end()) return it->second;
    const std::string path = rel.empty() || rel[0] == '/' ? rel : dir + "/" + rel;
    cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
    if (img.empty()) fail(file, n, "cannot read texture '" + path + "'");
    cv::Rect r(static_cast<int>(crop[0] * img.cols), static_cast<int>(crop[1] * img.rows),
               0, 0);
    r.width = std::max(1, static_cast<int>(crop[2] * img.cols) - r.x);
    r.height = std::max(1, static_cast<int>(crop[3] * img.rows) - r.y);
    img = img(r).clone();
    const int q = ((rot / 90) % 4 + 4) % 4;
    if (q == 1) cv::rotate(img, img, cv::ROTATE_90_CLOCKWISE);
    if (q == 2) cv::rotate(img, img, cv::ROTATE_180);
    if (q == 3) cv::rotate(img, img, cv::ROTATE_90_COUNTERCLOCKWISE);
    if (flip) cv::flip(img, img, 1);
    return addTexture(k.str(), img);
  }

  int addTexture(const std::string& name, const cv::Mat& img, const cv::Mat& skin = cv::Mat()) {
    Texture t;
    t.name = name;
    auto level0 = [](const cv::Mat& m, std::vector<Texture::Level>* pyr) {
      pyr->resize(1);
      Texture::Level& L = (*pyr)[0];
      L.width = m.cols;
      L.height = m.rows;
      L.pixels.resize(m.total());
      for (int y = 0; y < m.rows; ++y)
        std::copy(m.ptr<unsigned char>(y), m.ptr<unsigned char>(y) + m.cols,
                  L.pixels.begin() + static_cast<size_t>(y) * m.cols);
    };
    level0(img, &t.levels);
    if (!skin.empty()) level0(skin, &t.skin);
    t.buildMips();
    world->textures.push_back(std::move(t));
    const int id = static_cast<int>(world->textures.size()) - 1;
    cache[name] = id;
    return id;
  }
};

// A vertical quad of width w from z0 to z1 centred at c, its front facing direction yaw.
Quad verticalQuad(const Eigen::Vector2d& c, double yaw, double w, double z0, double z1) {
  const Eigen::Vector3d right(-std::sin(yaw), std::cos(yaw), 0);
  Quad q;
  q.u = right * w;
  q.v = Eigen::Vector3d(0, 0, z1 - z0);
  q.origin = Eigen::Vector3d(c.x(), c.y(), z0) - 0.5 * q.u;
  return q;
}

// The quads of an upright box (4 sides + optional top), tiled with `tile` metres (0 = one
// texture per face).
void boxQuads(const Eigen::Vector2d& c, double hx, double hy, double yaw, double z0, double z1,
              int tex, double tile, bool top, double shade, std::vector<Quad>* out) {
  const Eigen::Vector2d ex(std::cos(yaw), std::sin(yaw)), ey(-std::sin(yaw), std::cos(yaw));
  const double h = z1 - z0;
  struct Side { Eigen::Vector2d center; double yaw, width, shade; };
  const Side sides[4] = {{c + hx * ex, yaw, 2 * hy, 1.0},
                         {c - hx * ex, yaw + M_PI, 2 * hy, 0.85},
                         {c + hy * ey, yaw + M_PI / 2, 2 * hx, 0.93},
                         {c - hy * ey, yaw - M_PI / 2, 2 * hx, 0.78}};
  for (const Side& s : sides) {
    if (s.width <= 0) continue;
    Quad q = verticalQuad(s.center, s.yaw, s.width, z0, z1);
    q.texture = tex;
    q.shade = shade * s.shade;
    q.repeat_u = tile > 0 ? s.width / tile : 1;
    q.repeat_v = tile > 0 ? h / tile : 1;
    out->push_back(q);
  }
  if (top) {
    Quad q;
    q.origin = Eigen::Vector3d(c.x(), c.y(), z1) -
               Eigen::Vector3d(hx * ex.x() + hy * ey.x(), hx * ex.y() + hy * ey.y(), 0);
    q.u = Eigen::Vector3d(2 * hx * ex.x(), 2 * hx * ex.y(), 0);
    q.v = Eigen::Vector3d(2 * hy * ey.x(), 2 * hy * ey.y(), 0);
    q.texture = tex;
    q.shade = shade * 1.1;
    q.repeat_u = tile > 0 ? 2 * hx / tile : 1;
    q.repeat_v = tile > 0 ? 2 * hy / tile : 1;
    out->push_back(q);
  }
}

// Procedural face texture: dark hair, a skin-toned ellipse, eyes and a mouth; `skin` gets the
// mask of the skin-coloured ellipse. On the 0.18 x 0.26 m head front the ellipse (centre
// texel (32, 36), half axes 23 x 21 texels) is 13 x 17 cm (World::faceEllipse).
constexpr double kFaceCu = 32, kFaceCv = 36, kFaceAu = 23, kFaceAv = 21, kFaceTex = 64;
constexpr double kHeadHeight = 0.26, kHeadHalfWidth = 0.09, kHeadHalfDepth = 0.1;
cv::Mat faceImage(cv::Mat* skin) {
  cv::Mat img(64, 64, CV_8UC1, cv::Scalar(45));
  *skin = cv::Mat(64, 64, CV_8UC1, cv::Scalar(0));
  const cv::Point c(static_cast<int>(kFaceCu), static_cast<int>(kFaceCv));
  const cv::Size ax(static_cast<int>(kFaceAu), static_cast<int>(kFaceAv));
  cv::ellipse(*skin, c, ax, 0, 0, 360, cv::Scalar(255), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, c, ax, 0, 0, 360, cv::Scalar(170), cv::FILLED, cv::LINE_AA);
  cv::circle(img, {23, 30}, 4, cv::Scalar(40), cv::FILLED, cv::LINE_AA);
  cv::circle(img, {41, 30}, 4, cv::Scalar(40), cv::FILLED, cv::LINE_AA);
  cv::ellipse(img, {32, 47}, {9, 4}, 0, 0, 180, cv::Scalar(90), 2, cv::LINE_AA);
  cv::line(img, {32, 34}, {30, 42}, cv::Scalar(130), 2, cv::LINE_AA);
  return img;
}

// Hands: plain skin (grey 160 with a full skin mask).
cv::Mat handImage(cv::Mat* skin) {
  *skin = cv::Mat(8, 8, CV_8UC1, cv::Scalar(255));
  return cv::Mat(8, 8, CV_8UC1, cv::Scalar(160));
}

// Default colours by person index: clothing (hue, saturation) including near-skin hues (coral,
// brown, beige), skin tones around the thesis' (11 deg, 0.5).
Eigen::Vector2d defaultClothing(size_t i) {
  static const double c[8][2] = {{0, 0},    {225, 0.6}, {8, 0.45},  {130, 0.45},
                                 {35, 0.3}, {18, 0.5},  {355, 0.6}, {210, 0.4}};
  return {c[i % 8][0], c[i % 8][1]};
}
Eigen::Vector2d defaultSkin(size_t i) {
  static const double s[6][2] = {{11, 0.5}, {9, 0.45}, {13, 0.55}, {10, 0.52}, {12, 0.47}, {14, 0.5}};
  return {s[i % 6][0], s[i % 6][1]};
}

Eigen::Vector2d vec2(const std::vector<double>& v) { return {v[0], v[1]}; }

}  // namespace

namespace {
void buildPyramid(std::vector<Texture::Level>* pyr) {
  std::vector<Texture::Level>& levels = *pyr;
  if (levels.empty()) return;
  levels.resize(1);
  using Level = Texture::Level;
  while (levels.back().width > 1 && levels.back().height > 1) {
    const Level& a = levels.back();
    Level b;
    b.width = a.width / 2;
    b.height = a.height / 2;
    b.pixels.resize(static_cast<size_t>(b.width) * b.height);
    for (int y = 0; y < b.height; ++y)
      for (int x = 0; x < b.width; ++x) {
        const unsigned char* p = &a.pixels[static_cast<size_t>(2 * y) * a.width + 2 * x];
        b.pixels[static_cast<size_t>(y) * b.width + x] =
            static_cast<unsigned char>((p[0] + p[1] + p[a.width] + p[a.width + 1] + 2) / 4);
      }
    levels.push_back(std::move(b));
  }
}
}  // namespace

void Texture::buildMips() {
  buildPyramid(&levels);
  buildPyramid(&skin);
}

void World::peopleQuads(double t, std::vector<Quad>* out) const {
  for (const Person& p : people) {
    Eigen::Vector2d xy;
    double yaw;
    p.poseAt(t, &xy, &yaw);
    const double body_top = p.height - kHeadHeight;
    // Legs and torso: a box 0.46 wide and 0.26 deep (x = facing direction).
    size_t first = out->size();
    boxQuads(xy, 0.13, 0.23, yaw, 0.0, body_top, p.body_texture, 0, false, 1.0, out);
    for (size_t k = first; k < out->size(); ++k) {
      (*out)[k].hue = p.clothing.x();
      (*out)[k].saturation = p.clothing.y();
    }
    // Hands: 6 x 8 x 10 cm at the sides of the torso, 0.45 of the height up.
    if (p.hand_texture >= 0) {
      const Eigen::Vector2d ey(-std::sin(yaw), std::cos(yaw)), ex(std::cos(yaw), std::sin(yaw));
      const double zh = 0.45 * p.height;
      for (const double side : {-1.0, 1.0}) {
        first = out->size();
        boxQuads(xy + side * 0.27 * ey + 0.03 * ex, 0.04, 0.03, yaw, zh, zh + 0.1,
                 p.hand_texture, 0, true, 1.0, out);
        for (size_t k = first; k < out->size(); ++k) {
          (*out)[k].skin_hue = p.skin.x();
          (*out)[k].skin_saturation = p.skin.y();
        }
      }
    }
    // Head: flat-shaded box with the face picture on the front.
    first = out->size();
    boxQuads(xy, kHeadHalfDepth, kHeadHalfWidth, yaw, body_top, p.height, -1, 0, true, 0.45, out);
    (*out)[first].texture = p.face_texture;
    (*out)[first].shade = 1.0;
    (*out)[first].skin_hue = p.skin.x();
    (*out)[first].skin_saturation = p.skin.y();
  }
}

void World::faceEllipse(size_t i, double t, Eigen::Vector3d* center, Eigen::Vector3d* right,
                        Eigen::Vector3d* up, Eigen::Vector3d* normal) const {
  const Person& p = people.at(i);
  Eigen::Vector2d xy;
  double yaw;
  p.poseAt(t, &xy, &yaw);
  const Eigen::Vector3d ex(std::cos(yaw), std::sin(yaw), 0), ey(-std::sin(yaw), std::cos(yaw), 0);
  const double body_top = p.height - kHeadHeight;
  // The front quad spans right = ey (texture column 0 at -hy), up = z (texture row 0 at the top).
  const double a = kFaceCu / kFaceTex, b = 1.0 - kFaceCv / kFaceTex;
  *center = Eigen::Vector3d(xy.x(), xy.y(), body_top) + kHeadHalfDepth * ex +
            (2 * a - 1) * kHeadHalfWidth * ey + b * kHeadHeight * Eigen::Vector3d::UnitZ();
  *right = ey * (kFaceAu / kFaceTex * 2 * kHeadHalfWidth);
  *up = Eigen::Vector3d::UnitZ() * (kFaceAv / kFaceTex * kHeadHeight);
  *normal = ex;
}

int World::personTouching(double x, double y, double radius, double t) const {
  for (size_t i = 0; i < people.size(); ++i) {
    Eigen::Vector2d xy;
    double yaw;
    people[i].poseAt(t, &xy, &yaw);
    if ((xy - Eigen::Vector2d(x, y)).norm() < radius + Person::kRadius) return static_cast<int>(i);
  }
  return -1;
}

bool World::collides(double x, double y, double radius, double z_max_robot) const {
  if (x - radius < min_x || y - radius < min_y || x + radius > max_x || y + radius > max_y)
    return true;
  for (const Footprint& f : footprints) {
    if (f.z_min >= z_max_robot) continue;
    const double c = std::cos(f.yaw), s = std::sin(f.yaw);
    const double dx = x - f.center.x(), dy = y - f.center.y();
    const double lx = c * dx + s * dy, ly = -s * dx + c * dy;
    const double qx = std::max(0.0, std::abs(lx) - f.half_size.x());
    const double qy = std::max(0.0, std::abs(ly) - f.half_size.y());
    if (qx * qx + qy * qy < radius * radius) return true;
  }
  return false;
}

World loadWorld(const std::string& yaml_path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(yaml_path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(yaml_path + ":0: cannot open world file");
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(yaml_path + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  World w;
  Loader L;
  L.file = yaml_path;
  const size_t slash = yaml_path.find_last_of('/');
  L.dir = slash == std::string::npos ? "." : yaml_path.substr(0, slash);
  L.world = &w;
  if (!root.IsMap()) fail(yaml_path, root, "world file must be a YAML map");
  try {
    w.source = yaml_path;
    w.name = L.str(root, "name", "world");

    const YAML::Node floor = root["floor"];
    if (!floor || !floor.IsMap()) fail(yaml_path, root, "missing map 'floor'");
    const auto mn = L.vec(floor, "min", 2, true), mx = L.vec(floor, "max", 2, true);
    w.min_x = mn[0];
    w.min_y = mn[1];
    w.max_x = mx[0];
    w.max_y = mx[1];
    if (w.max_x <= w.min_x || w.max_y <= w.min_y)
      fail(yaml_path, floor["max"], "floor 'max' must be greater than 'min'");
    {
      Quad q;
      q.origin = Eigen::Vector3d(w.min_x, w.min_y, 0);
      q.u = Eigen::Vector3d(w.max_x - w.min_x, 0, 0);
      q.v = Eigen::Vector3d(0, w.max_y - w.min_y, 0);
      q.texture = L.texture(floor, "texture", false);
      const double tile = L.num(floor, "tile", 1.0, false, 1e-3);
      q.repeat_u = q.u.norm() / tile;
      q.repeat_v = q.v.norm() / tile;
      q.shade = L.num(floor, "shade", 1.0, false, 0, 4);
      w.quads.push_back(q);
    }
    const YAML::Node ceil = root["ceiling"];
    if (ceil) {
      w.ceiling_height = L.num(ceil, "height", 2.6, false, 0.5, 50);
      Quad q;
      q.origin = Eigen::Vector3d(w.min_x, w.min_y, w.ceiling_height);
      q.u = Eigen::Vector3d(0, w.max_y - w.min_y, 0);
      q.v = Eigen::Vector3d(w.max_x - w.min_x, 0, 0);
      q.texture = L.texture(ceil, "texture", false);
      const double tile = L.num(ceil, "tile", 2.0, false, 1e-3);
      q.repeat_u = q.u.norm() / tile;
      q.repeat_v = q.v.norm() / tile;
      q.shade = L.num(ceil, "shade", 1.0, false, 0, 4);
      w.quads.push_back(q);
    }
    const auto start = L.vec(root, "start", 3, false, {0.5 * (w.min_x + w.max_x),
                                                      0.5 * (w.min_y + w.max_y), 0});
    w.start = Eigen::Vector3d(start[0], start[1], start[2] * kDeg);
    if (root["home_base"]) {
      const auto hb = L.vec(root, "home_base", 3, true);
      w.has_home_base = true;
      w.home_base = Eigen::Vector3d(hb[0], hb[1], hb[2] * kDeg);
    }

    const YAML::Node wd = root["wall_defaults"] ? root["wall_defaults"] : YAML::Node();
    const YAML::Node walls = root["walls"];
    if (walls && !walls.IsSequence()) fail(yaml_path, walls, "'walls' must be a list");
    for (const YAML::Node& n : walls ? walls : YAML::Node(YAML::NodeType::Sequence)) {
      if (!n.IsMap()) fail(yaml_path, n, "each wall must be a map");
      Wall wall;
      wall.from = vec2(L.vec(n, "from", 2, true));
      wall.to = vec2(L.vec(n, "to", 2, true));
      const double len = (wall.to - wall.from).norm();
      if (len < 1e-3) fail(yaml_path, n, "wall 'from' and 'to' coincide");
      wall.thickness = L.num(n, "thickness", wd ? L.num(wd, "thickness", 0.1) : 0.1, false,
                             0.01, 5);
      wall.height = L.num(n, "height", wd ? L.num(wd, "height", w.ceiling_height)
                                          : w.ceiling_height, false, 0.05, 50);
      int tex = L.texture(n, "texture", false);
      if (tex < 0 && wd) tex = L.texture(wd, "texture", false);
      const double tile = L.num(n, "tile", wd ? L.num(wd, "tile", 1.0, false, 1e-3) : 1.0,
                                false, 1e-3);
      if (n["doors"]) {
        if (!n["doors"].IsSequence()) fail(yaml_path, n["doors"], "'doors' must be a list");
        for (const YAML::Node& dn : n["doors"]) {
          Door d;
          d.at = L.num(dn, "at", 0, true, 0, len);
          d.width = L.num(dn, "width", 0.9, false, 0.1, len);
          d.height = L.num(dn, "height", 2.1, false, 0.1, wall.height);
          if (d.at - 0.5 * d.width < -1e-9 || d.at + 0.5 * d.width > len + 1e-9)
            fail(yaml_path, dn, "door does not fit inside its wall");
          wall.doors.push_back(d);
        }
      }
      std::sort(wall.doors.begin(), wall.doors.end(),
                [](const Door& a, const Door& b) { return a.at < b.at; });
      // Solid pieces between doors, lintels above them.
      const Eigen::Vector2d dir = (wall.to - wall.from) / len;
      const double yaw = std::atan2(dir.y(), dir.x());
      auto piece = [&](double s0, double s1, double z0, double z1) {
        if (s1 - s0 < 1e-6 || z1 - z0 < 1e-6) return;
        const Eigen::Vector2d c = wall.from + 0.5 * (s0 + s1) * dir;
        boxQuads(c, 0.5 * (s1 - s0), 0.5 * wall.thickness, yaw, z0, z1, tex, tile, false, 1.0,
                 &w.quads);
        Footprint f;
        f.center = c;
        f.half_size = Eigen::Vector2d(0.5 * (s1 - s0), 0.5 * wall.thickness);
        f.yaw = yaw;
        f.z_min = z0;
        f.z_max = z1;
        w.footprints.push_back(f);
      };
      double s = 0;
      for (const Door& d : wall.doors) {
        if (d.at - 0.5 * d.width < s - 1e-9) fail(yaml_path, n["doors"], "doors overlap");
        piece(s, d.at - 0.5 * d.width, 0, wall.height);
        piece(d.at - 0.5 * d.width, d.at + 0.5 * d.width, d.height, wall.height);
        s = d.at + 0.5 * d.width;
      }
      piece(s, len, 0, wall.height);
      w.walls.push_back(wall);
    }

    const YAML::Node boxes = root["boxes"];
    if (boxes && !boxes.IsSequence()) fail(yaml_path, boxes, "'boxes' must be a list");
    for (const YAML::Node& n : boxes ? boxes : YAML::Node(YAML::NodeType::Sequence)) {
      if (!n.IsMap()) fail(yaml_path, n, "each box must be a map");
      Box b;
      b.center = vec2(L.vec(n, "center", 2, true));
      const auto size = L.vec(n, "size", 3, true);
      for (int i = 0; i < 3; ++i)
        if (size[i] <= 0) fail(yaml_path, n["size"], "box 'size' must be positive");
      b.size = Eigen::Vector3d(size[0], size[1], size[2]);
      b.yaw = L.num(n, "yaw", 0) * kDeg;
      b.z_min = L.num(n, "z_min", 0, false, 0, 50);
      const int tex = L.texture(n, "texture", false);
      const double tile = L.num(n, "tile", 0, false, 0);
      boxQuads(b.center, 0.5 * b.size.x(), 0.5 * b.size.y(), b.yaw, b.z_min,
               b.z_min + b.size.z(), tex, tile, true, L.num(n, "shade", 1.0, false, 0, 4),
               &w.quads);
      Footprint f;
      f.center = b.center;
      f.half_size = 0.5 * b.size.head<2>();
      f.yaw = b.yaw;
      f.z_min = b.z_min;
      f.z_max = b.z_min + b.size.z();
      w.footprints.push_back(f);
      w.boxes.push_back(b);
    }

    const YAML::Node posters = root["posters"];
    if (posters && !posters.IsSequence()) fail(yaml_path, posters, "'posters' must be a list");
    for (const YAML::Node& n : posters ? posters : YAML::Node(YAML::NodeType::Sequence)) {
      if (!n.IsMap()) fail(yaml_path, n, "each poster must be a map");
      const auto c = L.vec(n, "center", 3, true);
      const auto size = L.vec(n, "size", 2, true);
      if (size[0] <= 0 || size[1] <= 0) fail(yaml_path, n["size"], "poster 'size' must be > 0");
      Quad q = verticalQuad({c[0], c[1]}, L.num(n, "yaw", 0, true) * kDeg, size[0],
                            c[2] - 0.5 * size[1], c[2] + 0.5 * size[1]);
      q.texture = L.texture(n, "texture", true);
      q.shade = L.num(n, "shade", 1.0, false, 0, 4);
      w.quads.push_back(q);
    }

    const YAML::Node people = root["people"];
    if (people && !people.IsSequence()) fail(yaml_path, people, "'people' must be a list");
    int face = -1, hand = -1;
    for (const YAML::Node& n : people ? people : YAML::Node(YAML::NodeType::Sequence)) {
      if (!n.IsMap()) fail(yaml_path, n, "each person must be a map");
      if (face < 0) {
        cv::Mat skin;
        const cv::Mat img = faceImage(&skin);
        face = L.addTexture("generated:face", img, skin);
        const cv::Mat himg = handImage(&skin);
        hand = L.addTexture("generated:hand", himg, skin);
      }
      Person p;
      p.position = vec2(L.vec(n, "at", 2, !n["path"], {0, 0}));
      p.yaw = L.num(n, "yaw", 0) * kDeg;
      p.height = L.num(n, "height", 1.7, false, 0.5, 2.5);
      p.speed = L.num(n, "speed", 0.5, false, 0, 5);
      p.start_time = L.num(n, "start_time", 0, false, 0, 1e6);
      if (n["once"]) p.once = n["once"].as<bool>();
      if (n["path"]) {
        if (!n["path"].IsSequence() || n["path"].size() < 2)
          fail(yaml_path, n["path"], "person 'path' must be a list of at least 2 [x, y]");
        for (const YAML::Node& pt : n["path"]) {
          if (!pt.IsSequence() || pt.size() != 2)
            fail(yaml_path, pt, "person path points must be [x, y]");
          p.path.emplace_back(pt[0].as<double>(), pt[1].as<double>());
        }
      }
      p.body_texture = L.texture(n, "body", false);
      p.face_texture = face;
      p.hand_texture = hand;
      const size_t idx = w.people.size();
      p.clothing = vec2(L.vec(n, "clothing", 2, false, {defaultClothing(idx).x(), defaultClothing(idx).y()}));
      p.skin = vec2(L.vec(n, "skin", 2, false, {defaultSkin(idx).x(), defaultSkin(idx).y()}));
      if (p.clothing.y() < 0 || p.clothing.y() > 1 || p.skin.y() < 0 || p.skin.y() > 1)
        fail(yaml_path, n, "person 'clothing'/'skin' saturation must be in [0, 1]");
      w.people.push_back(p);
    }
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(yaml_path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return w;
}

std::vector<Eigen::Vector2d> loadPath(const std::string& csv_path) {
  std::ifstream in(csv_path);
  if (!in) throw std::runtime_error(csv_path + ":0: cannot open path file");
  std::vector<Eigen::Vector2d> out;
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    const size_t b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    std::string s = line.substr(b);
    while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
    const size_t comma = s.find(',');
    if (comma == std::string::npos)
      throw std::runtime_error(csv_path + ":" + std::to_string(no) +
                               ": expected 'x,y', got '" + s + "'");
    double v[2];
    const std::string parts[2] = {s.substr(0, comma), s.substr(comma + 1)};
    for (int i = 0; i < 2; ++i) {
      size_t used = 0;
      try {
        v[i] = std::stod(parts[i], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      const size_t rest = parts[i].find_first_not_of(" \t", used);
      if (used == 0 || rest != std::string::npos || !std::isfinite(v[i]))
        throw std::runtime_error(csv_path + ":" + std::to_string(no) + ": '" + parts[i] +
                                 "' is not a number (expected 'x,y')");
    }
    out.emplace_back(v[0], v[1]);
  }
  if (out.empty()) throw std::runtime_error(csv_path + ":" + std::to_string(no) +
                                            ": path file has no waypoints");
  return out;
}

}  // namespace sim
}  // namespace sigma
