# Makes the Debian packages of the build folder BUILD into OUT (what `cpack -G DEB` does
# there), starting from an empty OUT so that no package of an earlier run is tested.
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${CPACK} -G DEB --config ${BUILD}/CPackConfig.cmake -B ${OUT}
  WORKING_DIRECTORY ${BUILD} RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "cpack failed (${rc})")
endif()
file(GLOB debs ${OUT}/*.deb)
if(NOT debs)
  message(FATAL_ERROR "cpack made no package in ${OUT}")
endif()
