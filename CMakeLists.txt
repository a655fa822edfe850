cmake_minimum_required(VERSION 3.16)
project(sigma_robot)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
add_compile_options(-Wall -Wno-unused-parameter)

set(SIGMA_CATKIN_COMPONENTS
  roscpp rospy nodelet pluginlib std_msgs std_srvs sensor_msgs geometry_msgs nav_msgs
  visualization_msgs tf2 tf2_ros tf2_geometry_msgs tf2_eigen image_transport
  camera_info_manager cv_bridge message_filters dynamic_reconfigure
  rosbag actionlib actionlib_msgs move_base_msgs diagnostic_msgs)
find_package(catkin REQUIRED COMPONENTS ${SIGMA_CATKIN_COMPONENTS} message_generation)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d flann calib3d video videoio highgui)
find_package(Eigen3 REQUIRED)
find_package(Ceres REQUIRED)
find_package(octomap REQUIRED)
find_package(yaml-cpp REQUIRED)

catkin_python_setup()

add_message_files(DIRECTORY msg)
add_service_files(DIRECTORY srv)
add_action_files(DIRECTORY action)
generate_messages(DEPENDENCIES std_msgs geometry_msgs sensor_msgs nav_msgs actionlib_msgs)

# Every cfg/*.cfg is a dynamic_reconfigure definition (must be executable).
file(GLOB SIGMA_CFG_FILES RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} cfg/*.cfg)
if(SIGMA_CFG_FILES)
  generate_dynamic_reconfigure_options(${SIGMA_CFG_FILES})
endif()

catkin_package(
  CATKIN_DEPENDS message_runtime ${SIGMA_CATKIN_COMPONENTS}
)

include_directories(src ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS}
  ${OCTOMAP_INCLUDE_DIRS})
# CI (make test, make test-fast: -DSIGMA_WERROR=ON): -Wall -Wextra, every warning an error;
# third-party headers become system headers (their warnings are not ours). Off by default so
# that a developer's build keeps its compiler cache.
option(SIGMA_WERROR "compile with -Wextra -Werror (CI)" OFF)
if(SIGMA_WERROR)
  add_compile_options(-Wextra -Werror)
  include_directories(SYSTEM ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR} ${OpenCV_INCLUDE_DIRS}
    ${OCTOMAP_INCLUDE_DIRS})
endif()

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
endif()

# Helper: sigma_gtest(name src... LIBS lib...) adds a ROS-free gtest beside the code.
function(sigma_gtest name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  if(CATKIN_ENABLE_TESTING)
    catkin_add_gtest(${name} ${ARG_UNPARSED_ARGUMENTS}
      WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(${name} ${ARG_LIBS} gtest_main)
    target_compile_definitions(${name} PRIVATE
      SIGMA_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  endif()
endfunction()

# Helper: every target that includes generated msg/srv/cfg headers depends on this.
set(SIGMA_GEN_DEPS ${PROJECT_NAME}_generate_messages_cpp)
if(SIGMA_CFG_FILES)
  list(APPEND SIGMA_GEN_DEPS ${PROJECT_NAME}_gencfg)
endif()

# One fragment per capability, in dependency order. Each defines its ROS-free core library
# (sigma_<cap>), its tests, its ros/ nodelets and its tools.
foreach(cap common sim camera features odometry slam mcl grid nav perception pomdp)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/src/${cap}/build.cmake)
    include(src/${cap}/build.cmake)
  endif()
endforeach()

install(FILES nodelet_plugins.xml DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
# Python node executables (supervisor, speech, face, ...): devel relays run /usr/bin/python3.
file(GLOB SIGMA_PY_NODES ${CMAKE_CURRENT_SOURCE_DIR}/nodes/*)
catkin_install_python(PROGRAMS ${SIGMA_PY_NODES} DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# maps/ holds the shipped sigma-SLAM maps of the simulator worlds (`make maps`; maps you make go to
# $ROS_HOME/maps); params/ holds the parameter files.
foreach(dir launch rviz worlds models cfg params maps)
  install(DIRECTORY ${dir}/ DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/${dir})
endforeach()

if(CATKIN_ENABLE_TESTING)
  file(GLOB SIGMA_ROSTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/*.test)
  foreach(t ${SIGMA_ROSTESTS})
    add_rostest(${t})
  endforeach()
  file(GLOB SIGMA_PYTESTS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} test/test_*.py)
  foreach(t ${SIGMA_PYTESTS})
    catkin_add_nosetests(${t})
  endforeach()
endif()
