# chop's ROS 1 packages, built inside the project's own CMake build with catkin's macros:
# chop_msgs (messages, actions, service) and chop_ros (the node, the skill server of the
# home example, the rostest tests). Catkin's devel space is build/.../ros/devel: the
# generated C++ headers, the Python modules and the node live there.
#
# Catkin's generators are Python programs that need Debian's python3 (catkin_pkg, genmsg);
# another python3 earlier on PATH may lack them.
set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python for catkin's generators" FORCE)
set(CATKIN_DEVEL_PREFIX ${CMAKE_CURRENT_BINARY_DIR}/devel)
# catkin's own gtest/nosetests wiring: the tests here are registered with CTest directly.
set(CATKIN_ENABLE_TESTING OFF)
set(CATKIN_SKIP_TESTING ON)
# catkin would otherwise make BUILD_SHARED_LIBS a cache option, for the whole project.
set(BUILD_SHARED_LIBS ON)
# Only the C++ and Python messages are used.
set(ENV{ROS_LANG_DISABLE} "genlisp")
set(CHOP_ROS_SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Every install rule of the ROS packages, catkin's own too, goes to the Debian package
# chop-ros (cmake/package.cmake).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME ros)

# Not catkin's setup.sh family and .catkin marker at the install prefix's root: chop is
# installed into ordinary prefixes (/usr/local, a user's folder), not into a ROS workspace.
set(CATKIN_INSTALL_INTO_PREFIX_ROOT FALSE)

# Included once here; the packages' own find_package(catkin ...) calls reuse it.
find_package(catkin REQUIRED)
add_subdirectory(chop_msgs)
add_subdirectory(chop_ros)
