# features: SIFT stereo matching -> 3D points with covariance (thesis §5.3).
add_library(sigma_features
  src/features/sift_stereo_matcher.cc src/features/stereo_calibration.cc
  src/features/match_refinement.cc src/features/view_matcher.cc
  src/features/sift_stereo_param_table.cc)
# opencv_video (findTransformECC) is an imported target of libopencv-dev's OpenCVConfig.
target_link_libraries(sigma_features sigma_common ${OpenCV_LIBS} opencv_video)

sigma_gtest(features_matcher_test src/features/sift_stereo_matcher_test.cc
  LIBS sigma_features)
sigma_gtest(features_sim_test src/features/sift_stereo_sim_test.cc
  LIBS sigma_features sigma_sim)
sigma_gtest(features_refinement_test src/features/match_refinement_test.cc
  LIBS sigma_features)
sigma_gtest(features_view_matcher_test src/features/view_matcher_test.cc
  LIBS sigma_features)
sigma_gtest(features_calibration_test src/features/stereo_calibration_test.cc
  LIBS sigma_features)

# rosrun sigma_robot stereo_match LEFT RIGHT [--calib stereo.yaml] [--json out.json]
add_executable(stereo_match src/features/tools/stereo_match_main.cc)
target_link_libraries(stereo_match sigma_features)

# rosrun sigma_robot match_views IMAGE1 IMAGE2 [--homography] [--truth H.xml] [--json out.json]
add_executable(match_views src/features/tools/match_views_main.cc)
target_link_libraries(match_views sigma_features)

# bench/features_bench: extraction + matching ms/frame (JSON lines).
add_executable(features_bench bench/features_bench.cc)
target_link_libraries(features_bench sigma_features)

# camera_info <-> stereo geometry (rectified or raw pair), shared by the nodelets and the
# offline runners of every capability (features/ros/stereo_info_geometry.h).
add_library(sigma_features_info src/features/ros/camera_info_calibration.cc
  src/features/ros/stereo_info_geometry.cc src/features/ros/stereo_input.cc)
target_link_libraries(sigma_features_info sigma_features sigma_common_ros sigma_camera ${catkin_LIBRARIES})
add_dependencies(sigma_features_info ${SIGMA_GEN_DEPS})
sigma_gtest(features_camera_info_test src/features/ros/camera_info_calibration_test.cc
  src/features/ros/stereo_info_geometry_test.cc src/features/ros/stereo_input_test.cc
  LIBS sigma_features_info)

# ROS bridge: sigma_robot/SiftStereoNodelet (nodelet_plugins.xml) and sift_stereo_node.
add_library(sigma_features_ros src/features/ros/sift_stereo_nodelet.cc)
target_link_libraries(sigma_features_ros sigma_features_info ${catkin_LIBRARIES})
add_dependencies(sigma_features_ros ${SIGMA_GEN_DEPS})

# rosrun sigma_robot stereo_raw_bag --in RECT.bag --out RAW.bag [distortion, rotations]:
# a rectified (simulator) bag re-written as a raw camera (features/ros/stereo_raw_bag_main.cc).
add_executable(stereo_raw_bag src/features/ros/stereo_raw_bag_main.cc)
target_link_libraries(stereo_raw_bag sigma_features_info ${catkin_LIBRARIES})
add_executable(sift_stereo_node src/features/ros/sift_stereo_node_main.cc)
target_link_libraries(sift_stereo_node ${catkin_LIBRARIES})
add_dependencies(sift_stereo_node sigma_features_ros)

install(TARGETS sigma_features sigma_features_info sigma_features_ros stereo_raw_bag stereo_match match_views sift_stereo_node features_bench
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
