// Simulator worlds: textured planes (floor, ceiling, walls with doors, boxes, posters) and
// people, loaded from a YAML file (format in docs/sim.md). ROS-free and OpenCV-free header.
//
// Frames: the world frame is z up; x/y span the floor. All lengths in metres, angles in the
// YAML file in degrees.
#pragma once
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sigma {
namespace sim {

// 8-bit grey texture with a mip pyramid (level 0 = full resolution, each level half size).
struct Texture {
  std::string name;  // file name (or generated name) for messages
  struct Level {
    int width = 0, height = 0;
    std::vector<unsigned char> pixels;  // row-major, width * height
  };
  std::vector<Level> levels;
  // Optional skin mask (same pyramid sizes; 255 = skin): rendered in skin colour (HSV hue
  // 11 deg, saturation 0.5, value = the grey level) in the colour image, grey elsewhere.
  std::vector<Level> skin;
  int width() const { return levels.empty() ? 0 : levels[0].width; }
  int height() const { return levels.empty() ? 0 : levels[0].height; }
  // Builds the mip pyramids from levels[0] and skin[0] (box filter, down to 1 pixel on the
  // short side).
  void buildMips();
};

// A textured parallelogram: points origin + a * u + b * v for a, b in [0, 1]. The front side
// is the side of u x v; back faces are not drawn unless two_sided. Texture coordinates at
// (a, b) are (a * repeat_u, b * repeat_v) in units of the whole texture (wrapping), so
// repeat = quad length / tile length for tiled surfaces and 1 for pictures. Texture row 0 is
// at b = 1 (the top of an upright picture when v points up).
struct Quad {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX();
  Eigen::Vector3d v = Eigen::Vector3d::UnitY();
  int texture = -1;  // index into World::textures; -1 = flat grey `shade`
  double repeat_u = 1, repeat_v = 1;
  double shade = 1.0;  // brightness factor applied to the texture (or grey 128 * shade)
  bool two_sided = false;
  // Colour view only: HSV hue [deg] and saturation of the surface (0 = grey; value = the grey
  // level) and of its texture's skin texels (people's faces and hands).
  double hue = 0, saturation = 0;
  double skin_hue = 11, skin_saturation = 0.5;
};

struct Door {
  double at = 0;         // distance of the door's centre from the wall's `from` end
  double width = 0.9;
  double height = 2.1;
};

struct Wall {
  Eigen::Vector2d from = Eigen::Vector2d::Zero(), to = Eigen::Vector2d::Zero();
  double thickness = 0.1;
  double height = 2.6;
  std::vector<Door> doors;
};

// Axis-aligned-in-yaw box standing on z_min (tables, cabinets, the home base).
struct Box {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Ones();  // x, y, z extents before the yaw
  double yaw = 0;                                   // rad
  double z_min = 0;
};

// An upright textured figure (body box, two skin-coloured hands at its sides, head box with a
// face on the front: a skin ellipse of 13 x 17 cm, see faceEllipse()). Static at
// `position` facing `yaw`, or walking along `path` (back and forth) at `speed`.
struct Person {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double yaw = 0;  // rad, direction the face looks at
  double height = 1.7;
  std::vector<Eigen::Vector2d> path;  // optional waypoints; position is ignored if set
  double speed = 0.5;                 // m/s along the path
  int body_texture = -1, face_texture = -1, hand_texture = -1;
  // Colour view: clothing and skin as (HSV hue [deg], saturation); YAML `clothing: [h, s]`,
  // `skin: [h, s]`, by default from a palette by the person's index (docs/sim.md).
  Eigen::Vector2d clothing = Eigen::Vector2d::Zero();
  Eigen::Vector2d skin = Eigen::Vector2d(11, 0.5);
  // Scripted walker: waits at path[0] until start_time [s], then walks; `once`: one pass,
  // then stands at the last point (default: back and forth for ever).
  double start_time = 0;
  bool once = false;
  // Time [s] this walker has stood still yielding to the robot (walkerYields; simulation
  // state advanced by SimRobot::step, hence mutable): its walk runs that much later.
  mutable double waited = 0;
  static constexpr double kRadius = 0.25;  // collision disc of the body [m]

  // A walk given at run time to a standing person (startWalk, the simulator's
  // /sim/walk_person): from where it stood at `start` along `out` at `speed`, stands at the
  // end for `wait` s (<= 0: for good), then along `back` to `position` and faces `yaw` again.
  // Yielding to the robot (`waited`) delays it like a scripted walk. Inactive while `out` is
  // empty.
  struct Walk {
    std::vector<Eigen::Vector2d> out, back;
    double start = 0, speed = 0, wait = 0, yaw0 = 0;
  };
  Walk walk;
  // Starts a walk at sim time t from the person's current pose through `points`. Throws
  // std::invalid_argument with walkRefusal's reason when it cannot be given.
  void startWalk(double t, const std::vector<Eigen::Vector2d>& points, double speed,
                 double wait);
  // Why such a walk cannot be given ("" = it can): a scripted walker, no points, speed <= 0.
  // startWalk throws it; the simulator's /sim/walk_person answers it.
  std::string walkRefusal(const std::vector<Eigen::Vector2d>& points, double speed) const;
  // True while a walk is under way at time t (not yet back home; always for wait <= 0).
  bool walking(double t) const;

  // Position and facing direction at sim time t (path: ping-pong along the waypoints; a
  // walk: out, wait, back).
  void poseAt(double t, Eigen::Vector2d* xy, double* yaw_out) const;
};

// Walkers stop for the robot, as real people do: true if the walker's step from sim time t to
// t + dt would bring its body disc closer than `safety` [m] to the robot's disc (centre
// `robot`, radius `robot_radius`) and closer than it is now. A walker that stands still, or
// moves away from the robot, never yields.
bool walkerYields(const Person& p, double t, double dt, const Eigen::Vector2d& robot,
                  double robot_radius, double safety);

// Upright footprint of an obstacle on the floor (for the occupancy grid): a rectangle.
struct Footprint {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half_size = Eigen::Vector2d::Zero();
  double yaw = 0;
  double z_min = 0, z_max = 0;
};

struct World {
  std::string name;
  std::string source;  // the YAML file it was loaded from
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // floor extent
  double ceiling_height = 2.6;
  bool has_home_base = false;
  Eigen::Vector3d home_base = Eigen::Vector3d::Zero();  // x, y, yaw (rad)
  Eigen::Vector3d start = Eigen::Vector3d::Zero();      // robot start x, y, yaw (rad)

  std::vector<Texture> textures;
  std::vector<Quad> quads;  // all static geometry, ready to render
  std::vector<Wall> walls;
  std::vector<Box> boxes;
  std::vector<Person> people;
  std::vector<Footprint> footprints;  // walls (split at doors) and boxes

  // Appends the quads of all people at sim time t.
  void peopleQuads(double t, std::vector<Quad>* out) const;
  // The skin ellipse of person i's face at time t: centre (world), half axes along the face's
  // right and up directions [m], and the face's outward normal.
  void faceEllipse(size_t i, double t, Eigen::Vector3d* center, Eigen::Vector3d* right,
                   Eigen::Vector3d* up, Eigen::Vector3d* normal) const;
  // True if the disc of `radius` around (x, y) overlaps an obstacle footprint lower than
  // z_max_robot or leaves the floor.
  bool collides(double x, double y, double radius, double z_max_robot = 1.5) const;
  // True if the disc overlaps a person's body disc (Person::kRadius) at sim time t.
  bool collidesPerson(double x, double y, double radius, double t) const {
    return personTouching(x, y, radius, t) >= 0;
  }
  // Index of the first person whose body disc the disc overlaps at sim time t, or -1.
  int personTouching(double x, double y, double radius, double t) const;
};

// Loads a world file. Textures are resolved relative to the file's directory. Throws
// std::runtime_error("<file>:<line>: <what>") on any problem (missing key, bad value,
// unreadable texture...).
World loadWorld(const std::string& yaml_path);

// Path files: one waypoint "x,y" (metres, world frame) per line; blank lines and lines
// starting with '#' are skipped. Throws std::runtime_error("<file>:<line>: <what>").
std::vector<Eigen::Vector2d> loadPath(const std::string& csv_path);

}  // namespace sim
}  // namespace sigma
