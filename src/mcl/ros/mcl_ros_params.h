// sigma-MCL parameters from ROS private params (defaults = sigma::mcl::MclParams; docs/mcl.md).
#pragma once
#include <ros/node_handle.h>

#include "mcl/sigma_mcl.h"

namespace sigma {

inline mcl::MclParams mclParamsFromRos(const ros::NodeHandle& pnh) {
  mcl::MclParams p;
  int seed = 0;
  pnh.param("particles", p.particles, p.particles);
  pnh.param("mixing_ratio", p.mixing_ratio, p.mixing_ratio);
  pnh.param("seed", seed, 0);
  p.seed = static_cast<uint64_t>(seed);
  pnh.param("dual_candidates", p.dual.candidates, p.dual.candidates);
  double ratio = p.correspondences.ratio;
  pnh.param("ratio", ratio, ratio);
  p.correspondences.ratio = static_cast<float>(ratio);
  pnh.param("outlier_d2", p.observation.outlier_d2, p.observation.outlier_d2);
  pnh.param("min_trans_sigma", p.motion.min_trans_sigma, p.motion.min_trans_sigma);
  pnh.param("min_rot_sigma", p.motion.min_rot_sigma, p.motion.min_rot_sigma);
  pnh.param("odom_alpha1", p.motion.alpha1, p.motion.alpha1);
  pnh.param("odom_alpha2", p.motion.alpha2, p.motion.alpha2);
  pnh.param("odom_alpha3", p.motion.alpha3, p.motion.alpha3);
  pnh.param("odom_alpha4", p.motion.alpha4, p.motion.alpha4);
  pnh.param("lost_inlier_ratio", p.lost_inlier_ratio, p.lost_inlier_ratio);
  pnh.param("lost_frames", p.lost_frames, p.lost_frames);
  pnh.param("lost_track_max_inliers", p.lost_track_max_inliers, p.lost_track_max_inliers);
  pnh.param("lost_min_offfloor_inliers", p.lost_min_offfloor_inliers, p.lost_min_offfloor_inliers);
  pnh.param("floor_band", p.floor_band, p.floor_band);
  pnh.param("init_min_inliers", p.init_min_inliers, p.init_min_inliers);
  pnh.param("weight_min_inliers", p.weight_min_inliers, p.weight_min_inliers);
  pnh.param("weight_support_radius", p.weight_support_radius, p.weight_support_radius);
  pnh.param("weight_support_floor", p.weight_support_floor, p.weight_support_floor);
  pnh.param("threads", p.threads, p.threads);  // 0 = all cores
  pnh.param("min_particles", p.min_particles, p.min_particles);  // 0 = particles
  pnh.param("max_particles", p.max_particles, p.max_particles);
  pnh.param("kld_err", p.kld_err, p.kld_err);
  pnh.param("kld_z", p.kld_z, p.kld_z);
  pnh.param("initial_pose_grace", p.initial_pose_grace, p.initial_pose_grace);
  p.correspondences.threads = p.dual.threads = p.threads;
  return p;
}

}  // namespace sigma
