#include "odometry/vo_param_table.h"

namespace sigma {

ParamTable visualOdometryParamTable(VisualOdometryParams* p) {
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
  return t;
}

}  // namespace sigma
