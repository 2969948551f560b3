# The Debian packages (cmake/package.cmake): CPack makes them, a test unpacks them into a
# temporary root and runs what they hold (the tool on the home example, chop serve from
# the shipped configuration, the Python module, the man pages, systemd-analyze verify on
# the unit), and lintian checks them. Release builds only: the sanitizer build's tool is
# not what a robot installs.
if(CHOP_SANITIZE OR NOT TARGET chop_tool)
  return()
endif()
find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: the package tests are not registered")
  return()
endif()
set(chop_packages_dir ${PROJECT_BINARY_DIR}/packages)
add_test(NAME package.build
  COMMAND ${CMAKE_COMMAND} -DCPACK=${CMAKE_CPACK_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DOUT=${chop_packages_dir} -P ${CMAKE_CURRENT_SOURCE_DIR}/build_packages.cmake)
set_tests_properties(package.build PROPERTIES FIXTURES_SETUP chop_packages TIMEOUT 300)

set(chop_package_env
  "CHOP_PACKAGES_DIR=${chop_packages_dir}" "CHOP_TOOL=$<TARGET_FILE:chop_tool>" "CHOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "CHOP_VERSION=${PROJECT_VERSION}" "CHOP_WITH_PYTHON=${CHOP_BUILD_PYTHON}" "CHOP_WITH_ROS=${CHOP_BUILD_ROS}")
add_test(NAME package.contents COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/package_test.py)
add_test(NAME package.lintian COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/lintian_test.py)
set_tests_properties(package.contents package.lintian PROPERTIES
  FIXTURES_REQUIRED chop_packages ENVIRONMENT "${chop_package_env}" SKIP_RETURN_CODE 77 TIMEOUT 300)
