# Run by CPack (CPACK_PRE_BUILD_SCRIPTS) on the staged files of the packages, before it
# packs them, to do what Debian's packaging tools do for the ROS files catkin installs:
# - no Python bytecode (genmsg byte-compiles the message modules it installs; Python
#   writes its own on the robot, for the Python it has);
# - pkg-config files in the multiarch folder, where pkg-config looks for this
#   architecture's (lib/pkgconfig is for no architecture in particular).
file(GLOB_RECURSE staged LIST_DIRECTORIES true "${CPACK_TEMPORARY_DIRECTORY}/*")
foreach(path IN LISTS staged)
  if(IS_DIRECTORY "${path}" AND path MATCHES "/__pycache__$")
    file(REMOVE_RECURSE "${path}")
  endif()
endforeach()
if(CPACK_CHOP_MULTIARCH)
  file(GLOB pkgconfig_dirs LIST_DIRECTORIES true "${CPACK_TEMPORARY_DIRECTORY}/*/usr/lib/pkgconfig")
  foreach(dir IN LISTS pkgconfig_dirs)
    get_filename_component(lib "${dir}" DIRECTORY)
    file(MAKE_DIRECTORY "${lib}/${CPACK_CHOP_MULTIARCH}")
    file(RENAME "${dir}" "${lib}/${CPACK_CHOP_MULTIARCH}/pkgconfig")
  endforeach()
endif()
