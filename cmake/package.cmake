# The Debian packages of chop, made by CPack: `cpack -G DEB` in the build folder (or the
# `package` target) writes them to packages/ there.
#   chop          the tool, its man pages, chop-serve.service and /etc/chop/serve.toml,
#                 README, docs and examples in /usr/share/doc/chop
#   libchop-dev   the static library, its headers and its CMake package (find_package(chop))
#   python3-chop  the Python module, in /usr/lib/python3/dist-packages (when built)
#   chop-ros      the ROS 1 node and messages (when built)
# A robot installs chop and, as it needs them, python3-chop or chop-ros; only a machine
# that builds against chop needs libchop-dev. Each package's Depends comes from
# dpkg-shlibdeps on what it links, plus what its scripts and headers need.
#
# The install rules name their package by component: tool, dev, python, ros. What only a
# package holds (the absolute /etc and /lib/systemd paths, the Debian copyright and
# changelog) is EXCLUDE_FROM_ALL, so `cmake --install --prefix DIR` never writes there.
include(GNUInstallDirs)

# Man pages from the tool's own --help (cmake/man_pages.cmake), for chop and each subcommand.
find_program(CHOP_HELP2MAN help2man)
find_program(CHOP_GZIP gzip)
if(CHOP_HELP2MAN AND CHOP_GZIP AND NOT CHOP_SANITIZE)
  set(CHOP_MAN_DIR ${PROJECT_BINARY_DIR}/man)
  add_custom_command(OUTPUT ${CHOP_MAN_DIR}/chop.1.gz
    COMMAND ${CMAKE_COMMAND} -DCHOP=$<TARGET_FILE:chop_tool> -DHELP2MAN=${CHOP_HELP2MAN} -DGZIP=${CHOP_GZIP}
            -DVERSION=${PROJECT_VERSION} -DOUT=${CHOP_MAN_DIR} -P ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
    DEPENDS chop_tool ${PROJECT_SOURCE_DIR}/cmake/man_pages.cmake
    COMMENT "Writing the man pages from chop --help")
  add_custom_target(chop_man_pages ALL DEPENDS ${CHOP_MAN_DIR}/chop.1.gz)
  install(DIRECTORY ${CHOP_MAN_DIR}/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT tool)
elseif(NOT CHOP_SANITIZE AND "$ENV{CI}" STREQUAL "true")
  message(FATAL_ERROR "CI=true: help2man or gzip is missing, the man pages cannot be written (scripts/deps.sh build installs help2man)")
endif()

# Documentation and examples. Examples are data here: no file of theirs is executable.
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR} COMPONENT tool)
install(DIRECTORY docs/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/docs COMPONENT tool)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples COMPONENT tool
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE GROUP_READ WORLD_READ)

# The service, and its configuration (a conffile: dpkg keeps an admin's edits).
install(FILES packaging/serve.toml DESTINATION /etc/chop COMPONENT tool EXCLUDE_FROM_ALL)
install(FILES packaging/chop-serve.service DESTINATION /lib/systemd/system COMPONENT tool EXCLUDE_FROM_ALL)

set(CHOP_PACKAGE_MAINTAINER "chop maintainers <maintainers@users.noreply.chop.example>"
  CACHE STRING "The Maintainer of chop's Debian packages")

# Each package's copyright and changelog (dated SOURCE_DATE_EPOCH when set, for a
# reproducible package).
string(TIMESTAMP CHOP_PACKAGE_DATE "%a, %d %b %Y %H:%M:%S +0000" UTC)
configure_file(packaging/changelog.in ${PROJECT_BINARY_DIR}/packaging/changelog @ONLY)
execute_process(COMMAND gzip -9nc ${PROJECT_BINARY_DIR}/packaging/changelog
  OUTPUT_FILE ${PROJECT_BINARY_DIR}/packaging/changelog.gz RESULT_VARIABLE chop_gzip_failed)
if(chop_gzip_failed)
  message(FATAL_ERROR "gzip could not compress the package's changelog")
endif()

set(chop_package_components tool dev)
set(CPACK_DEBIAN_TOOL_PACKAGE_NAME chop)
set(CPACK_DEBIAN_DEV_PACKAGE_NAME libchop-dev)
if(CHOP_BUILD_PYTHON)
  list(APPEND chop_package_components python)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_NAME python3-chop)
endif()
if(CHOP_BUILD_ROS)
  list(APPEND chop_package_components ros)
  set(CPACK_DEBIAN_ROS_PACKAGE_NAME chop-ros)
endif()
foreach(component IN LISTS chop_package_components)
  string(TOUPPER ${component} upper)
  install(FILES packaging/copyright ${PROJECT_BINARY_DIR}/packaging/changelog.gz
    DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/doc/${CPACK_DEBIAN_${upper}_PACKAGE_NAME} COMPONENT ${component} EXCLUDE_FROM_ALL)
endforeach()

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME chop)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR}/packages)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL ${chop_package_components})
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${CHOP_PACKAGE_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

# Descriptions: a synopsis line, then the extended text (CPack indents it; an empty line
# separates paragraphs).
set(CPACK_DEBIAN_TOOL_PACKAGE_SECTION science)
set(CPACK_COMPONENT_TOOL_DESCRIPTION "HTN planner and executive for service robots
chop plans with hierarchical task networks (JSHOP2 and HDDL domains; JSHOP2's
plans byte for byte) and runs them as a robot's executive: requests from
people ordered by a priority table, actions given to the robot's skills,
replanning on failures and world changes.

This package holds the chop tool (check, plan, validate, run, serve, convert),
its man pages, and chop-serve.service, which runs chop serve with the
configuration in /etc/chop/serve.toml (shipped disabled).")
set(CPACK_DEBIAN_TOOL_PACKAGE_CONTROL_EXTRA
  ${PROJECT_SOURCE_DIR}/packaging/conffiles ${PROJECT_SOURCE_DIR}/packaging/postinst
  ${PROJECT_SOURCE_DIR}/packaging/prerm ${PROJECT_SOURCE_DIR}/packaging/postrm)

set(CPACK_DEBIAN_DEV_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "nlohmann-json3-dev, libfmt-dev")
set(CPACK_COMPONENT_DEV_DESCRIPTION "HTN planner and executive for service robots - development files
chop plans with hierarchical task networks and runs them as a robot's
executive.

This package holds the static library libchop, its C++20 headers
(chop/chop.h, chop/executive.h) and its CMake package: find_package(chop)
and target_link_libraries(app PRIVATE chop::chop).")

if(CHOP_BUILD_PYTHON)
  set(CPACK_DEBIAN_PYTHON_PACKAGE_SECTION python)
  # The extension is built for one Python 3.X (its file name says cpython-3X).
  math(EXPR chop_python_next_minor "${Python3_VERSION_MINOR} + 1")
  set(CPACK_DEBIAN_PYTHON_PACKAGE_DEPENDS
    "python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}~), python3 (<< ${Python3_VERSION_MAJOR}.${chop_python_next_minor})")
  set(CPACK_COMPONENT_PYTHON_DESCRIPTION "HTN planner and executive for service robots - Python 3 module
chop plans with hierarchical task networks and runs them as a robot's
executive.

This package holds the Python module chop: chop.Session plans,
chop.Executive drives a robot loop.")
endif()

if(CHOP_BUILD_ROS)
  set(CPACK_DEBIAN_ROS_PACKAGE_SECTION science)
  # The node's libraries come from dpkg-shlibdeps; its scripts and the generated
  # message modules need Python and these ROS modules.
  set(CPACK_DEBIAN_ROS_PACKAGE_DEPENDS
    "python3, python3-rospy, python3-roslaunch, python3-actionlib, python3-actionlib-msgs, python3-std-msgs")
  set(CPACK_COMPONENT_ROS_DESCRIPTION "HTN planner and executive for service robots - ROS 1 node
chop plans with hierarchical task networks and runs them as a robot's
executive.

This package holds the ROS 1 packages chop_msgs (messages, actions, a
service) and chop_ros (the node, the home example's skill server and its
launch file).")
endif()

# After each package's files are staged and before they are packed: what Debian's own
# packaging tools would do for the ROS files (cmake/package_staged.cmake).
set(CPACK_PRE_BUILD_SCRIPTS ${PROJECT_SOURCE_DIR}/cmake/package_staged.cmake)
if(CMAKE_LIBRARY_ARCHITECTURE)
  set(CPACK_CHOP_MULTIARCH ${CMAKE_LIBRARY_ARCHITECTURE})
endif()

include(CPack)
