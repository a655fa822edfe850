# common: camera model, poses, TUM files, landmark map files, atomic writes (ROS-free).
add_library(sigma_common
  src/common/stereo_camera.cc src/common/pose.cc src/common/tum_io.cc
  src/common/atomic_file.cc src/common/landmark.cc)
target_link_libraries(sigma_common stdc++fs)

sigma_gtest(common_test src/common/common_test.cc LIBS sigma_common)
