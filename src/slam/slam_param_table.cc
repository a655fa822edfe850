#include "slam/slam_param_table.h"

#include <stdexcept>

namespace sigma {
namespace slam {

ParamTable slamParamTable(SlamParams* p) {
  ParamTable t("sigma_slam");
  t.add("particles", &p->particles)
      .add("proposal", [p](const std::string& v) {
        if (v != "mixture" && v != "standard")
          throw std::invalid_argument("'" + v + "' is not mixture or standard");
        p->mixture = v == "mixture";
      })
      .add("mixture", &p->mixture)
      .add("seed", &p->seed)
      .add("old_age", &p->old_age)
      .add("old_share_threshold", &p->old_share_threshold)
      .add("max_mixing_ratio", &p->max_mixing_ratio)
      .add("lost_inlier_share", &p->lost_inlier_share)
      .add("max_innovation", [p](const std::string& v) {
        size_t n = 0;
        const double x = std::stod(v, &n);
        if (n != v.size()) throw std::invalid_argument("'" + v + "' is not a number");
        p->max_innovation = p->global.max_innovation = x;
      })
      .add("motion_cov_scale", &p->motion_cov_scale)
      .add("observation_cov_scale", &p->observation_cov_scale)
      .add("resample_threshold", &p->resample_threshold)
      .add("ekf_gate", &p->ekf_gate)
      .add("global_candidates", &p->global.candidates)
      .add("global_subset", &p->global.subset)
      .add("max_new_depth", &p->max_new_depth)
      .add("max_new_sigma", &p->max_new_sigma)
      .add("prune_window", &p->prune_window)
      .add("min_observations_to_save", &p->min_observations_to_save)
      .add("match_ratio", &p->association.ratio)
      .add("match_max_distance", &p->association.max_distance)
      .add("planar", &p->planar);
  return t;
}

}  // namespace slam
}  // namespace sigma
