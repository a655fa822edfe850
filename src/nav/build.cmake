# nav: costmap (static + local obstacle layer, inflation), global planners (bfs, astar, ompl),
# floor detector, path-following POMDP; the NavigatorNodelet and the map loader (src/nav/ros),
# tools (src/nav/tools) and the benchmark (bench/nav_bench.cc).
find_package(ompl REQUIRED)
add_library(sigma_nav src/nav/costmap.cc src/nav/planner.cc src/nav/grid_buffer.cc src/nav/ompl_planner.cc
  src/nav/floor_model.cc src/nav/obstacle_view.cc src/nav/path_follow_pomdp.cc
  src/nav/navigator.cc)
target_include_directories(sigma_nav PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(sigma_nav sigma_pomdp sigma_common ${OMPL_LIBRARIES} ${OpenCV_LIBS} yaml-cpp)
set_target_properties(sigma_nav PROPERTIES POSITION_INDEPENDENT_CODE ON)

sigma_gtest(nav_test src/nav/costmap_test.cc src/nav/planner_test.cc src/nav/floor_model_test.cc
  src/nav/path_follow_pomdp_test.cc src/nav/navigator_test.cc src/nav/obstacle_view_test.cc src/nav/world_scenarios_test.cc LIBS sigma_nav)
sigma_gtest(nav_view_test src/nav/stereo_view_test.cc LIBS sigma_nav sigma_sim)

add_executable(nav_train_floor src/nav/tools/train_floor_main.cc)
target_link_libraries(nav_train_floor sigma_nav sigma_sim)
add_executable(nav_path_follow src/nav/tools/path_follow_main.cc)
target_link_libraries(nav_path_follow sigma_nav)
add_executable(nav_view_phantoms src/nav/tools/view_phantoms_main.cc)
target_link_libraries(nav_view_phantoms sigma_nav sigma_sim)
target_compile_definitions(nav_view_phantoms PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

add_executable(nav_bench bench/nav_bench.cc)
target_link_libraries(nav_bench sigma_nav sigma_sim)
target_compile_definitions(nav_bench PRIVATE SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

install(TARGETS sigma_nav nav_bench nav_train_floor nav_path_follow nav_view_phantoms
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# ROS side: the NavigatorNodelet (libsigma_nav_ros), navigator_node, map_loader.
add_library(sigma_nav_ros src/nav/ros/navigator_nodelet.cc)
target_link_libraries(sigma_nav_ros sigma_nav sigma_common_ros ${catkin_LIBRARIES})
add_dependencies(sigma_nav_ros ${SIGMA_GEN_DEPS})
add_executable(navigator_node src/nav/ros/navigator_node_main.cc)
target_link_libraries(navigator_node ${catkin_LIBRARIES})
add_dependencies(navigator_node sigma_nav_ros)
add_executable(map_loader src/nav/ros/map_loader_main.cc)
target_link_libraries(map_loader sigma_slam ${catkin_LIBRARIES})
install(TARGETS sigma_nav_ros navigator_node map_loader
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
