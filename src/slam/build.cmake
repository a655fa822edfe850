# slam: sigma-SLAM, Rao-Blackwellised particle filter stereo SLAM with the mixture proposal
# (thesis chapter 6). Core (ROS-free) + ros/ nodelet + tools/ offline runner.
add_library(sigma_slam
  src/slam/shared_landmark_map.cc src/slam/observation_model.cc src/slam/motion_model.cc
  src/slam/landmark_catalog.cc src/slam/global_proposal.cc src/slam/sigma_slam.cc
  src/slam/synthetic_scenario.cc src/slam/occupancy_grid.cc src/slam/dense_mapper.cc
  src/slam/map_io.cc)
target_link_libraries(sigma_slam sigma_common ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES} yaml-cpp stdc++fs)

sigma_gtest(slam_test
  src/slam/shared_landmark_map_test.cc src/slam/observation_model_test.cc
  src/slam/global_proposal_test.cc src/slam/sigma_slam_test.cc
  src/slam/map_io_test.cc
  LIBS sigma_slam)
