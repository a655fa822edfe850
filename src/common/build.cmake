# common: camera model, poses, TUM files, landmark map files, atomic writes, descriptor
# search, rigid fits (ROS-free).
add_library(sigma_common
  src/common/stereo_camera.cc src/common/pose.cc src/common/tum_io.cc
  src/common/atomic_file.cc src/common/landmark.cc src/common/descriptor_index.cc
  src/common/rigid_transform.cc src/common/param_file.cc)
target_link_libraries(sigma_common stdc++fs opencv_core opencv_flann yaml-cpp)

sigma_gtest(common_test src/common/common_test.cc src/common/descriptor_index_test.cc
  src/common/rigid_transform_test.cc src/common/param_file_test.cc src/common/stage_timer_test.cc
  LIBS sigma_common)

# common/ros: msg <-> core conversions and the bag reader of the offline runners.
add_library(sigma_common_ros src/common/ros/conversions.cc src/common/ros/bag_stereo_reader.cc)
target_link_libraries(sigma_common_ros sigma_common ${catkin_LIBRARIES} ${OpenCV_LIBS})
add_dependencies(sigma_common_ros ${SIGMA_GEN_DEPS})
sigma_gtest(common_ros_conversions_test src/common/ros/conversions_test.cc LIBS sigma_common_ros)
sigma_gtest(common_ros_bag_reader_test src/common/ros/bag_stereo_reader_test.cc LIBS sigma_common_ros)
if(TARGET common_ros_conversions_test)
  add_dependencies(common_ros_conversions_test ${SIGMA_GEN_DEPS})
  add_dependencies(common_ros_bag_reader_test ${SIGMA_GEN_DEPS})
endif()
