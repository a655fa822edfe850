#include "odometry/vo_param_table.h"

namespace sigma {

ParamTable visualOdometryParamTable(VisualOdometryParams* p, MotionSourceParams* source) {
  ParamTable t("visual_odometry");
  t.add("match_ratio", &p->match_ratio)
      .add("max_descriptor_distance", &p->max_descriptor_distance)
      .add("mutual", &p->mutual)
      .add("max_depth", &p->max_depth)
      .add("essential_init", &p->essential_init)
      .add("ransac_threshold_px", &p->essential.threshold_px)
      .add("ransac_iterations", &p->essential.max_iterations)
      .add("ransac_confidence", &p->essential.confidence)
      .add("seed", &p->essential.seed)
      .add("pixel_sigma", &p->refiner.pixel_sigma)
      .add("huber_sigmas", &p->refiner.huber_sigmas)
      .add("max_iterations", &p->refiner.max_iterations)
      .add("use_right_image", &p->refiner.use_right_image)
      .add("symmetric", &p->refiner.symmetric)
      .add("scale_covariance", &p->refiner.scale_covariance)
      .add("inlier_px", &p->inlier_px)
      .add("min_matches", &p->min_matches)
      .add("min_inliers", &p->min_inliers)
      .add("frame_rate", &p->frame_rate)
      .add("max_speed", &p->max_speed)
      .add("max_angular_speed", &p->max_angular_speed)
      .add("max_translation", &p->max_translation)
      .add("max_rotation", &p->max_rotation);
  if (source)
    t.add("use_wheel_odometry", &source->use_wheel)
        .add("fuse_wheel_odometry", &source->fuse)
        .add("wheel_gate_chi2", &source->gate_chi2)
        .add("vo_covariance_scale", &source->vo_covariance_scale)
        .add("odom_alpha1", &source->wheel.alpha1)
        .add("odom_alpha2", &source->wheel.alpha2)
        .add("odom_alpha3", &source->wheel.alpha3)
        .add("odom_alpha4", &source->wheel.alpha4)
        .add("odom_min_rot_sigma", &source->wheel.min_rot_sigma)
        .add("odom_min_trans_sigma", &source->wheel.min_trans_sigma);
  return t;
}

}  // namespace sigma
