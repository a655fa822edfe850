# mcl: sigma-MCL, 6-DoF Monte-Carlo localization in a 3D SIFT landmark map (thesis ch. 5).
add_library(sigma_mcl
  src/mcl/landmark_map.cc src/mcl/correspondences.cc src/mcl/observation_model.cc
  src/mcl/pose_fit.cc src/mcl/motion_model.cc src/mcl/resampling.cc src/mcl/dual_proposal.cc
  src/mcl/ransac_localizer.cc src/mcl/sigma_mcl.cc)
target_link_libraries(sigma_mcl sigma_common stdc++fs)
find_package(Threads REQUIRED)  # per-frame loops in parallel (src/common/parallel_for.h)
target_link_libraries(sigma_mcl Threads::Threads)

# Synthetic worlds/views for the tests and the benchmark.
add_library(sigma_mcl_synthetic src/mcl/synthetic_scene.cc)
target_link_libraries(sigma_mcl_synthetic sigma_common)

sigma_gtest(mcl_test
  src/mcl/observation_model_test.cc src/mcl/dual_proposal_test.cc src/mcl/resampling_test.cc
  src/mcl/landmark_map_test.cc src/mcl/ransac_localizer_test.cc src/mcl/motion_model_test.cc
  src/mcl/sigma_mcl_test.cc
  LIBS sigma_mcl sigma_mcl_synthetic)

# Benchmark: ms per filter update (no SIFT) with 100 / 500 / 5000 particles.
add_executable(mcl_bench bench/mcl_bench.cc)
target_link_libraries(mcl_bench sigma_mcl sigma_mcl_synthetic opencv_features2d opencv_flann)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/mcl/ros/build_ros.cmake)
  include(src/mcl/ros/build_ros.cmake)
endif()
