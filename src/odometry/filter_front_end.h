// The front end of the σSLAM and σMCL filters, shared by their nodelets and their offline
// tools (slam_offline, mcl_offline), ROS-free: frame / vo-odom pairing, the motion of each
// frame (the one vo/odom -> motion conversion, else the wheel odometry through MotionSource,
// else none), motion accumulation between filter updates, update gating (amcl's update_min_d /
// update_min_a) and the count of dropped frames. The nodelet feeds it ROS messages converted
// by odometry/ros/vo_odom_msgs.h; the offline tools feed it what VoFrontEnd computes from
// the bag's images, so a number measured offline is the robot's number.
#pragma once
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "common/stereo_frame.h"
#include "odometry/motion_source.h"
#include "odometry/vo_front_end.h"

namespace sigma {

struct FilterFrontEndParams {
  double vo_wait = 0.5;      // [s] a frame waits this long (sensor time) for its vo/odom
  double update_min_d = 0;   // [m] the filter updates once the camera moved this far ...
  double update_min_a = 0;   // [rad] ... or turned this much (both 0: every frame)
  double update_period = 0;  // [s] ... or this long passed since the last update (gmapping's
                             // temporalUpdate; 0 = off; only with a distance/angle gate)
  // Wheel odometry for frames without vo/odom (fuse is forced off: vo/odom is already the
  // fused motion of the visual_odometry front end).
  MotionSourceParams source;
  int period_window = 15;    // frames used to estimate the frame period (dropped frames)
};

// One frame handed to the filter.
struct FilterStep {
  StereoFrame frame;
  // Camera motion since the previous *update* (accumulated over gated frames); ok() unless no
  // motion information at all; source = "visual" / "fused" / "wheel" (from vo/odom, as the
  // VO front end said, or "vo_odom" when it did not say) or "wheel" / "none" (this front end).
  MotionEstimate motion;
  bool has_odom = false;
  Eigen::Isometry3d odom_base = Eigen::Isometry3d::Identity();  // odom -> base_link
  bool update = true;        // false: gated (no filter update; only the tf is re-published)
  int dropped_before = 0;    // frames missing (by the frame period) just before this one
};

// The one vo/odom -> motion conversion: the step from sample `prev` to `cur` (consecutive
// frames): delta = prev.pose^-1 cur.pose, covariance = cur.twist_covariance * dt^2 moved to
// [roll, pitch, yaw, x, y, z] order (dt = cur.stamp - prev.stamp).
MotionEstimate motionBetween(const VoSample& prev, const VoSample& cur);

class FilterFrontEnd {
 public:
  explicit FilterFrontEnd(const FilterFrontEndParams& params = {});
  const FilterFrontEndParams& params() const { return params_; }
  void setParams(const FilterFrontEndParams& p);

  void addVo(const VoSample& s);
  // A frame with the wheel odometry at its stamp (nullptr: none) and base_link -> camera.
  // Returns false (and counts it dropped) when its stamp is not after the previous frame's.
  bool addFrame(const StereoFrame& frame, const Eigen::Isometry3d* odom_base,
                const Eigen::Isometry3d& base_to_cam);
  // The frames ready at sensor time `now` (their vo/odom arrived, a later one did, or they
  // waited vo_wait), in order. now < 0: all queued frames (end of a bag).
  std::vector<FilterStep> poll(double now);

  // Every frame updates regardless of the gating (e.g. σMCL before it is initialized).
  void setAlwaysUpdate(bool v) { always_update_ = v; }
  int droppedFrames() const { return dropped_; }
  int framesIn() const { return frames_in_; }
  double framePeriod() const { return period_; }
  const std::map<std::string, int>& sources() const { return sources_; }
  size_t queued() const { return queue_.size(); }
  void reset();

 private:
  struct Queued {
    StereoFrame frame;
    bool has_odom = false;
    Eigen::Isometry3d odom_base, base_to_cam;
    int dropped_before = 0;
  };
  FilterStep step(Queued& q);

  FilterFrontEndParams params_;
  MotionSource wheel_;
  std::deque<Queued> queue_;
  std::map<double, VoSample> vo_;  // stamp -> sample (recent)
  bool have_last_vo_ = false;
  VoSample last_vo_;               // the vo/odom of the previous processed frame
  double last_processed_ = -1;     // stamp of the previous processed frame
  double last_update_ = -1;        // stamp of the last frame that updated the filter
  double last_in_ = -1;
  std::deque<double> diffs_;
  double period_ = 0;
  int dropped_ = 0, frames_in_ = 0;
  bool acc_empty_ = true, always_update_ = false;
  MotionEstimate acc_;
  std::map<std::string, int> sources_;
};

}  // namespace sigma
