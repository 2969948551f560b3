# chop_ros: the node (src/), the examples' skill server and launch files, and the
# rostest tests, registered with CTest.
cmake_minimum_required(VERSION 3.25)
project(chop_ros CXX)
# ROS 1's message headers use std::allocator<void>::rebind, which C++20 removed: the
# node is C++17 (chop's public headers are).
set(CMAKE_CXX_STANDARD 17)
find_package(catkin REQUIRED COMPONENTS roscpp actionlib actionlib_msgs chop_msgs)
catkin_package(CATKIN_DEPENDS roscpp actionlib actionlib_msgs chop_msgs)

# chop's library target asks for C++20 of everything that links it; the node reaches
# the library through its public headers only (C++17-clean), so it links the archive.
add_library(chop_public_api INTERFACE)
target_include_directories(chop_public_api INTERFACE ${CHOP_ROS_SOURCE_DIR}/../include)
target_link_libraries(chop_public_api INTERFACE $<TARGET_FILE:chop> fmt::fmt ${CMAKE_DL_LIBS})
add_dependencies(chop_public_api chop)

add_executable(chop_ros_node src/main.cpp src/node.cpp)
set_target_properties(chop_ros_node PROPERTIES OUTPUT_NAME chop_ros)
target_include_directories(chop_ros_node SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(chop_ros_node PRIVATE chop_public_api ${catkin_LIBRARIES} chop_warnings)
add_dependencies(chop_ros_node chop_msgs_generate_messages_cpp chop)

# Installed where roslaunch looks (lib/chop_ros, share/chop_ros); an installed
# home.launch needs example:=FOLDER.
install(TARGETS chop_ros_node RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/skill_server.py scripts/request.py DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

# The latency benchmark's skill server (bench/ros/): built with the node, run by bench/ros/run.
add_executable(chop_ros_latency_bench ${PROJECT_SOURCE_DIR}/../../bench/ros/latency_skill.cpp)
set_target_properties(chop_ros_latency_bench PROPERTIES OUTPUT_NAME latency_skill)
target_include_directories(chop_ros_latency_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(chop_ros_latency_bench PRIVATE ${catkin_LIBRARIES} chop_warnings)
add_dependencies(chop_ros_latency_bench chop_msgs_generate_messages_cpp)

# The environment a ROS program of this build needs: the devel space first (generated
# Python modules, the node), the source folders for roslaunch's $(find ...), loopback only.
set(chop_ros_env
  "ROS_PACKAGE_PATH=${CHOP_ROS_SOURCE_DIR}:/usr/share"
  "CMAKE_PREFIX_PATH=${CATKIN_DEVEL_PREFIX}:/usr"
  "PYTHONPATH=${CATKIN_DEVEL_PREFIX}/lib/python3/dist-packages:/usr/lib/python3/dist-packages"
  "LD_LIBRARY_PATH=${CATKIN_DEVEL_PREFIX}/lib"
  "PATH=/usr/bin:/bin"
  "ROS_IP=127.0.0.1"
  "ROS_HOSTNAME=127.0.0.1"
  "ROS_HOME=${CMAKE_CURRENT_BINARY_DIR}/ros_home"
  "CHOP_SOURCE_DIR=${CHOP_ROS_SOURCE_DIR}/.."
  "CHOP_TOOL=$<TARGET_FILE:chop_tool>")
# A script that runs a command in that environment (the README's and bench's commands use it).
string(REPLACE ";" "\" \\\n  \"" chop_ros_env_lines "${chop_ros_env}")
file(GENERATE OUTPUT ${CATKIN_DEVEL_PREFIX}/chop-ros-env.sh CONTENT
"#!/bin/sh
# Runs a command with the environment of chop's ROS build: $0 roslaunch chop_ros home.launch
exec env \"${chop_ros_env_lines}\" \"$@\"
" FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE)

if(CHOP_BUILD_TESTS)
  foreach(t IN ITEMS order failure missing_server cancel malformed fleet fleet_missing_server)
    add_test(NAME ros.${t}
      COMMAND ${CMAKE_COMMAND} -E env ${chop_ros_env} ${CMAKE_CURRENT_SOURCE_DIR}/test/run_rostest.sh
              ${CMAKE_CURRENT_SOURCE_DIR}/test/${t}.test)
    # rostest starts its own master on a free port; the lock keeps the timing-sensitive
    # ROS tests off each other on a loaded machine.
    set_tests_properties(ros.${t} PROPERTIES RESOURCE_LOCK chop_ros TIMEOUT 180)
  endforeach()
  # Parameters that do not fit the problem: roslaunch (its own master) and the node's exit.
  add_test(NAME ros.bad_parameters
    COMMAND ${CMAKE_COMMAND} -E env ${chop_ros_env} /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test/test_bad_parameters.py)
  set_tests_properties(ros.bad_parameters PROPERTIES TIMEOUT 180)
endif()
