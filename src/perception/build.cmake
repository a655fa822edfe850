# perception: skin-colour face detector (Appendix A), Haar/LBP cascade, food-tray monitor
# (thesis §2.6) and the people map (§2.4); ROS-free core, nodelets in ros/, tools in tools/.
add_library(sigma_perception
  src/perception/skin_model.cc src/perception/face_detector.cc src/perception/tray_monitor.cc)
target_link_libraries(sigma_perception sigma_common ${OpenCV_LIBS} yaml-cpp)

sigma_gtest(perception_test src/perception/face_detector_test.cc
  src/perception/tray_monitor_test.cc LIBS sigma_perception)

install(TARGETS sigma_perception
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
