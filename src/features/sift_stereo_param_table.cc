#include "features/sift_stereo_param_table.h"

namespace sigma {

ParamTable siftStereoParamTable(SiftStereoParams* p) {
  ParamTable t("sift_stereo");
  t.add("max_keypoints", &p->max_keypoints)
      .add("keypoint_reference_area", &p->keypoint_reference_area)
      .add("octave_layers", &p->octave_layers)
      .add("first_octave", &p->first_octave)
      .add("contrast_threshold", &p->contrast_threshold)
      .add("edge_threshold", &p->edge_threshold)
      .add("ratio", &p->ratio)
      .add("mutual", &p->mutual)
      .add("max_descriptor_distance", &p->max_descriptor_distance)
      .add("row_tolerance", &p->row_tolerance)
      .add("epipolar_tolerance", &p->epipolar_tolerance)
      .add("min_disparity", &p->min_disparity)
      .add("max_disparity", &p->max_disparity)
      .add("max_scale_ratio", &p->max_scale_ratio)
      .add("subpixel", &p->subpixel)
      .add("subpixel_half_window", &p->subpixel_half_window)
      .add("subpixel_min_zncc", &p->subpixel_min_zncc)
      .add("uniqueness_ratio", &p->uniqueness_ratio)
      .add("uniqueness_half_window", &p->uniqueness_half_window)
      .add("pixel_sigma", &p->pixel_sigma)
      .add("disparity_sigma", &p->disparity_sigma);
  return t;
}

}  // namespace sigma
