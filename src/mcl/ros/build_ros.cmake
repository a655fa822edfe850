# mcl ROS side: sigma_robot/SigmaMclNodelet (libsigma_mcl_ros), sigma_mcl_node, and tools.
add_library(sigma_mcl_ros src/mcl/ros/sigma_mcl_nodelet.cc src/mcl/ros/map_publisher.cc)
target_link_libraries(sigma_mcl_ros sigma_mcl sigma_odometry_msgs sigma_common_ros ${catkin_LIBRARIES}
  ${OpenCV_LIBS} yaml-cpp)
add_dependencies(sigma_mcl_ros ${SIGMA_GEN_DEPS})
add_executable(sigma_mcl_node src/mcl/ros/sigma_mcl_node_main.cc)
target_link_libraries(sigma_mcl_node ${catkin_LIBRARIES})
add_dependencies(sigma_mcl_node sigma_mcl_ros)

install(TARGETS sigma_mcl sigma_mcl_ros sigma_mcl_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# Offline tools (bag -> trajectory; bag + ground truth -> truth landmark map).
add_executable(mcl_offline src/mcl/tools/mcl_offline_main.cc)
target_link_libraries(mcl_offline sigma_mcl sigma_features_info sigma_odometry sigma_odometry_msgs sigma_common_ros)
add_executable(mcl_build_truth_map src/mcl/tools/mcl_build_truth_map_main.cc)
target_link_libraries(mcl_build_truth_map sigma_features_info sigma_common_ros stdc++fs)
install(TARGETS mcl_offline mcl_build_truth_map RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# Hand-held (6-DoF) simulator run for the 3-D tracking test.
add_executable(mcl_render_3d src/mcl/tools/mcl_render_3d_main.cc)
target_link_libraries(mcl_render_3d sigma_sim_ros sigma_sim ${catkin_LIBRARIES} roslib stdc++fs)
install(TARGETS mcl_render_3d RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
