# odometry: stereo SIFT visual odometry (thesis §5.4): E-RANSAC + Ceres LM + covariance.
add_library(sigma_odometry
  src/odometry/essential_ransac.cc src/odometry/pose_refiner.cc src/odometry/visual_odometry.cc
  src/odometry/trajectory_covariance.cc src/odometry/motion_source.cc
  src/odometry/vo_front_end.cc src/odometry/filter_front_end.cc src/odometry/vo_param_table.cc)
target_link_libraries(sigma_odometry sigma_common Ceres::ceres)

sigma_gtest(odometry_core_test src/odometry/essential_ransac_test.cc
  src/odometry/pose_refiner_test.cc src/odometry/visual_odometry_test.cc
  src/odometry/trajectory_covariance_test.cc src/odometry/motion_source_test.cc
  src/odometry/filter_front_end_test.cc LIBS sigma_odometry)

# vo/odom -> VoSample for the filters' nodelets (odometry/ros/vo_odom_msgs.h).
add_library(sigma_odometry_msgs src/odometry/ros/vo_odom_msgs.cc)
target_link_libraries(sigma_odometry_msgs sigma_odometry ${catkin_LIBRARIES})

# ROS bridge: sigma_robot/VisualOdometryNodelet (nodelet_plugins.xml) and visual_odometry_node.
add_library(sigma_odometry_ros src/odometry/ros/visual_odometry_nodelet.cc)
target_link_libraries(sigma_odometry_ros sigma_odometry sigma_odometry_msgs sigma_features_info sigma_common_ros ${catkin_LIBRARIES})
add_dependencies(sigma_odometry_ros ${SIGMA_GEN_DEPS})
add_executable(visual_odometry_node src/odometry/ros/visual_odometry_node_main.cc)
target_link_libraries(visual_odometry_node ${catkin_LIBRARIES})
add_dependencies(visual_odometry_node sigma_odometry_ros)

# rosrun sigma_robot vo_offline --bag BAG --out vo.tum
add_executable(vo_offline src/odometry/tools/vo_offline_main.cc)
target_link_libraries(vo_offline sigma_odometry sigma_features_info sigma_common_ros)
add_dependencies(vo_offline ${SIGMA_GEN_DEPS})

install(TARGETS sigma_odometry sigma_odometry_msgs sigma_odometry_ros visual_odometry_node vo_offline
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Simulator frames: motion against the renderer's ground truth, black/blurred failures.
sigma_gtest(odometry_sim_test src/odometry/visual_odometry_sim_test.cc
  LIBS sigma_odometry sigma_features sigma_sim)

# bench/odometry_bench: VO ms/frame and the whole front end on simulator frames (JSON lines).
add_executable(odometry_bench bench/odometry_bench.cc)
target_link_libraries(odometry_bench sigma_odometry sigma_features sigma_sim)
target_compile_definitions(odometry_bench PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
