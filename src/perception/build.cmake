# perception: skin-colour face detector (Appendix A), Haar/LBP cascade, food-tray monitor
# (thesis §2.6) and the people map (§2.4); ROS-free core, nodelets in ros/, tools in tools/.
add_library(sigma_perception
  src/perception/skin_model.cc src/perception/face_detector.cc
  src/perception/cascade_face_detector.cc src/perception/tray_monitor.cc
  src/perception/people_map.cc)
target_link_libraries(sigma_perception sigma_common ${OpenCV_LIBS} opencv_objdetect yaml-cpp)

sigma_gtest(perception_test src/perception/face_detector_test.cc
  src/perception/tray_monitor_test.cc src/perception/people_map_test.cc LIBS sigma_perception)

# Evaluation on simulator frames (depends on src/sim; kept out of the core library).
add_library(sigma_perception_sim src/perception/stereo_depth.cc src/perception/face_eval.cc
  src/perception/people_eval.cc)
target_link_libraries(sigma_perception_sim sigma_perception sigma_sim ${OpenCV_LIBS})
sigma_gtest(perception_sim_test src/perception/face_eval_test.cc LIBS sigma_perception_sim)
# rosrun sigma_robot face_eval --world reception --frames 500 --seed 1 [--method cascade]
add_executable(face_eval src/perception/tools/face_eval_main.cc)
target_link_libraries(face_eval sigma_perception_sim ${catkin_LIBRARIES})
# rosrun sigma_robot people_map_eval --world reception --seed 1
add_executable(people_map_eval src/perception/tools/people_map_eval_main.cc)
target_link_libraries(people_map_eval sigma_perception_sim ${catkin_LIBRARIES})

# ROS bridge: sigma_robot/FaceDetectorNodelet (nodelet_plugins.xml) and face_detector_node.
add_library(sigma_perception_ros src/perception/ros/image_inputs.cc
  src/perception/ros/face_detector_nodelet.cc src/perception/ros/tray_monitor_nodelet.cc
  src/perception/ros/people_map_nodelet.cc)
target_link_libraries(sigma_perception_ros sigma_perception ${catkin_LIBRARIES})
add_dependencies(sigma_perception_ros ${SIGMA_GEN_DEPS})
add_executable(face_detector_node src/perception/ros/face_detector_node_main.cc)
target_link_libraries(face_detector_node ${catkin_LIBRARIES})
add_dependencies(face_detector_node sigma_perception_ros)
add_executable(tray_monitor_node src/perception/ros/tray_monitor_node_main.cc)
target_link_libraries(tray_monitor_node ${catkin_LIBRARIES})
add_dependencies(tray_monitor_node sigma_perception_ros)
add_executable(people_map_node src/perception/ros/people_map_node_main.cc)
target_link_libraries(people_map_node ${catkin_LIBRARIES})
add_dependencies(people_map_node sigma_perception_ros)
sigma_gtest(perception_ros_test src/perception/ros/image_inputs_test.cc LIBS sigma_perception_ros)

# rosrun sigma_robot face_train --image IMG --mask MASK --out skin.yaml
add_executable(face_train src/perception/tools/face_train_main.cc)
target_link_libraries(face_train sigma_perception)

install(TARGETS sigma_perception sigma_perception_ros sigma_perception_sim face_detector_node
  tray_monitor_node people_map_node
  face_train face_eval people_map_eval
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# bench/perception_bench: face detection per 320x240 frame, people-map update (JSON lines).
add_executable(perception_bench bench/perception_bench.cc)
target_link_libraries(perception_bench sigma_perception_sim)
target_compile_definitions(perception_bench PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
