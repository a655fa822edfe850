# common: camera model, poses, TUM files, landmark map files, atomic writes, descriptor
# search, rigid fits (ROS-free).
add_library(sigma_common
  src/common/stereo_camera.cc src/common/pose.cc src/common/tum_io.cc
  src/common/atomic_file.cc src/common/landmark.cc src/common/descriptor_index.cc
  src/common/rigid_transform.cc)
target_link_libraries(sigma_common stdc++fs opencv_core opencv_flann)

sigma_gtest(common_test src/common/common_test.cc src/common/descriptor_index_test.cc
  src/common/rigid_transform_test.cc LIBS sigma_common)
