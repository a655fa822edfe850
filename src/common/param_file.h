// Parameter files shared by the nodelets and the offline tools (docs/robustness.md):
// one YAML per capability (params/<node>.yaml) or per platform (params/kitti.yaml), with one
// section per node named as in launch/pipeline.launch, the keys being that node's ROS
// parameter names:
//   visual_odometry: {frame_rate: 10, max_speed: 30}
//   sift_stereo: {max_keypoints: 600}
// Launch files load them with <rosparam file=... command="load"/> (section = private
// namespace of the node); the tools read them with --params FILE (repeatable) and apply each
// section they run through a ParamTable naming the same parameters. ROS-free (yaml-cpp).
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace sigma {

// name -> setter for one capability's parameter struct. Setters parse from a string (YAML
// scalar): numbers, true/false.
class ParamTable {
 public:
  explicit ParamTable(std::string section) : section_(std::move(section)) {}
  const std::string& section() const { return section_; }
  ParamTable& add(const std::string& name, double* v);
  ParamTable& add(const std::string& name, float* v);
  ParamTable& add(const std::string& name, int* v);
  ParamTable& add(const std::string& name, unsigned* v);
  ParamTable& add(const std::string& name, unsigned long* v);
  ParamTable& add(const std::string& name, bool* v);
  ParamTable& add(const std::string& name, std::function<void(const std::string&)> setter);
  bool has(const std::string& name) const { return setters_.count(name) > 0; }
  std::vector<std::string> names() const;
  // Sets one parameter; throws std::invalid_argument "<where>: <section>/<name>: ..." for an
  // unknown name or a value of the wrong type.
  void set(const std::string& name, const std::string& value, const std::string& where) const;

 private:
  std::string section_;
  std::map<std::string, std::function<void(const std::string&)>> setters_;
};

// Applies the sections of the YAML file `path` whose names match a table (other sections are
// other nodes' and are skipped). Throws std::runtime_error naming the file for an unreadable
// or malformed file, a section that is not a map, an unknown key or a bad value. Returns the
// number of parameters set.
int applyParamFile(const std::string& path, const std::vector<const ParamTable*>& tables);

}  // namespace sigma
