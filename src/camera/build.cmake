# camera: stereo capture from image folders (left/right, KITTI, EuRoC) and V4L2 devices.
add_library(sigma_camera src/camera/stereo_sequence.cc src/camera/stereo_device.cc
  src/camera/stereo_rectifier.cc)
target_link_libraries(sigma_camera ${OpenCV_LIBS} stdc++fs)

sigma_gtest(camera_stereo_sequence_test src/camera/stereo_sequence_test.cc LIBS sigma_camera)
sigma_gtest(camera_stereo_device_test src/camera/stereo_device_test.cc LIBS sigma_camera)
sigma_gtest(camera_stereo_rectifier_test src/camera/stereo_rectifier_test.cc LIBS sigma_camera)

# The capture nodelet (nodelet_plugins.xml: lib/libsigma_camera_ros) and its node.
add_library(sigma_camera_ros src/camera/ros/stereo_capture_nodelet.cc)
target_link_libraries(sigma_camera_ros sigma_camera sigma_common_ros ${catkin_LIBRARIES})
add_dependencies(sigma_camera_ros ${SIGMA_GEN_DEPS})
add_executable(stereo_capture_node src/camera/ros/stereo_capture_node.cc)
target_link_libraries(stereo_capture_node ${catkin_LIBRARIES})
install(TARGETS sigma_camera sigma_camera_ros stereo_capture_node
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
