# odometry: stereo SIFT visual odometry (thesis §5.4): E-RANSAC + Ceres LM + covariance.
add_library(sigma_odometry
  src/odometry/essential_ransac.cc src/odometry/pose_refiner.cc src/odometry/visual_odometry.cc)
target_link_libraries(sigma_odometry sigma_common Ceres::ceres)

sigma_gtest(odometry_core_test src/odometry/essential_ransac_test.cc
  src/odometry/pose_refiner_test.cc src/odometry/visual_odometry_test.cc LIBS sigma_odometry)
