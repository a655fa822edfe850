# slam: sigma-SLAM, Rao-Blackwellised particle filter stereo SLAM with the mixture proposal
# (thesis chapter 6). Core (ROS-free) + ros/ nodelet + tools/ offline runner.
add_library(sigma_slam
  src/slam/shared_landmark_map.cc src/slam/observation_model.cc src/slam/motion_model.cc
  src/slam/landmark_catalog.cc src/slam/global_proposal.cc src/slam/sigma_slam.cc
  src/slam/synthetic_scenario.cc src/slam/occupancy_grid.cc src/slam/dense_mapper.cc
  src/slam/map_io.cc src/slam/slam_param_table.cc)
find_package(Threads REQUIRED)  # particles weighted and updated in parallel (common/parallel_for.h)
target_link_libraries(sigma_slam sigma_common ${OpenCV_LIBS} ${OCTOMAP_LIBRARIES} yaml-cpp stdc++fs
  Threads::Threads)

sigma_gtest(slam_test
  src/slam/shared_landmark_map_test.cc src/slam/observation_model_test.cc
  src/slam/global_proposal_test.cc src/slam/sigma_slam_test.cc
  src/slam/map_io_test.cc
  LIBS sigma_slam)

# rosrun sigma_robot slam_offline --bag BAG --out-traj slam.tum [--out-map DIR] ...
add_executable(slam_offline src/slam/tools/slam_offline_main.cc)
target_link_libraries(slam_offline sigma_slam sigma_odometry sigma_odometry_msgs sigma_features_info sigma_common_ros)
add_dependencies(slam_offline ${SIGMA_GEN_DEPS})

# ROS bridge: sigma_robot/SigmaSlamNodelet (nodelet_plugins.xml) and sigma_slam_node.
add_library(sigma_slam_ros src/slam/ros/sigma_slam_nodelet.cc src/slam/ros/slam_messages.cc)
target_link_libraries(sigma_slam_ros sigma_slam sigma_odometry_msgs sigma_features_info sigma_common_ros ${catkin_LIBRARIES})
add_dependencies(sigma_slam_ros ${SIGMA_GEN_DEPS})
add_executable(sigma_slam_node src/slam/ros/sigma_slam_node_main.cc)
target_link_libraries(sigma_slam_node ${catkin_LIBRARIES})
add_dependencies(sigma_slam_node sigma_slam_ros)

install(TARGETS sigma_slam sigma_slam_ros sigma_slam_node slam_offline
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# rosrun sigma_robot slam_grid_check --map DIR (--truth GRID.yaml | --world office)
add_executable(slam_grid_check src/slam/tools/slam_grid_check_main.cc)
target_link_libraries(slam_grid_check sigma_slam sigma_sim)
target_compile_definitions(slam_grid_check PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
install(TARGETS slam_grid_check RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# bench/slam_filter_bench: the filter's stages per frame on the synthetic room (JSON lines).
add_executable(slam_filter_bench bench/slam_filter_bench.cc)
target_link_libraries(slam_filter_bench sigma_slam)
