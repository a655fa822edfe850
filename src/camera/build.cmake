# camera: stereo capture from image folders (left/right, KITTI, EuRoC) and V4L2 devices.
add_library(sigma_camera src/camera/stereo_sequence.cc src/camera/stereo_device.cc)
target_link_libraries(sigma_camera ${OpenCV_LIBS} stdc++fs)

sigma_gtest(camera_stereo_sequence_test src/camera/stereo_sequence_test.cc LIBS sigma_camera)
sigma_gtest(camera_stereo_device_test src/camera/stereo_device_test.cc LIBS sigma_camera)
