# sim: headless stereo simulator (worlds, software stereo renderer, differential-drive base,
# waypoint driver), its ROS shells (SimNodelet, sim_node) and tools (sim_record, ...).
add_library(sigma_sim
  src/sim/world.cc src/sim/person_motion.cc src/sim/stereo_renderer.cc src/sim/diff_drive.cc src/sim/sim_robot.cc
  src/sim/waypoint_driver.cc src/sim/true_grid.cc src/sim/people_truth.cc src/sim/tray_scene.cc
  src/sim/random_path.cc)
target_link_libraries(sigma_sim sigma_common ${OpenCV_LIBS} yaml-cpp)

sigma_gtest(sim_world_test src/sim/world_test.cc LIBS sigma_sim)
sigma_gtest(sim_stereo_renderer_test src/sim/stereo_renderer_test.cc LIBS sigma_sim)
sigma_gtest(sim_people_truth_test src/sim/people_truth_test.cc LIBS sigma_sim)
sigma_gtest(sim_tray_scene_test src/sim/tray_scene_test.cc LIBS sigma_sim)
# rosrun sigma_robot sim_tray _scene:=thesis  (the food-tray camera, tray/image_raw)
add_executable(sim_tray src/sim/ros/sim_tray_main.cc)
target_link_libraries(sim_tray sigma_sim_ros sigma_sim ${catkin_LIBRARIES} roslib)

# ROS side: message builders + the nodelet (libsigma_sim_ros, see nodelet_plugins.xml).
add_library(sigma_sim_ros src/sim/ros/sim_msgs.cc src/sim/ros/sim_nodelet.cc)
target_link_libraries(sigma_sim_ros sigma_sim ${catkin_LIBRARIES} roslib)
add_dependencies(sigma_sim_ros ${SIGMA_GEN_DEPS})

add_executable(sim_node src/sim/ros/sim_node_main.cc)
target_link_libraries(sim_node ${catkin_LIBRARIES})
add_dependencies(sim_node sigma_sim_ros)

add_executable(sim_record src/sim/tools/sim_record_main.cc)
target_link_libraries(sim_record sigma_sim_ros sigma_sim ${catkin_LIBRARIES} roslib)

# rosrun sigma_robot random_path --world office --seed 3 --length 50 --out path.csv
add_executable(random_path src/sim/tools/random_path_main.cc)
target_link_libraries(random_path sigma_sim ${catkin_LIBRARIES} roslib)
install(TARGETS random_path RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
sigma_gtest(sim_random_path_test src/sim/random_path_test.cc LIBS sigma_sim)

add_executable(sim_render_bench bench/sim_render_bench.cc)
target_link_libraries(sim_render_bench sigma_sim)
target_compile_definitions(sim_render_bench PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(sim_snapshot src/sim/tools/sim_snapshot_main.cc)
target_link_libraries(sim_snapshot sigma_sim)
sigma_gtest(sim_diff_drive_test src/sim/diff_drive_test.cc LIBS sigma_sim)
sigma_gtest(sim_waypoint_driver_test src/sim/waypoint_driver_test.cc LIBS sigma_sim)
sigma_gtest(sim_true_grid_test src/sim/true_grid_test.cc LIBS sigma_sim)

add_executable(sim_export_grid src/sim/tools/sim_export_grid_main.cc)
target_link_libraries(sim_export_grid sigma_sim)

install(TARGETS sigma_sim sigma_sim_ros sim_node sim_record sim_export_grid sim_snapshot sim_tray
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
sigma_gtest(sim_robot_test src/sim/sim_robot_test.cc LIBS sigma_sim)
