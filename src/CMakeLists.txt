# The chop library, one folder per stage; each stage uses only the ones listed before it:
# diag -> sexpr -> lang -> state -> logic -> search -> priority -> exec -> io -> api (include/chop).
# Each stage lists its own sources in <stage>/sources.cmake.
add_library(chop STATIC)
add_library(chop::chop ALIAS chop)
foreach(stage diag sexpr lang state logic search priority exec io api)
  include(${CMAKE_CURRENT_SOURCE_DIR}/${stage}/sources.cmake)
endforeach()
target_include_directories(chop
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/chop/detail>)
target_compile_features(chop PUBLIC cxx_std_20)
# fmt header-only: four files use it, and its shared library was one more for every chop
# program to load at start (docs/performance.md, start-up).
target_link_libraries(chop PUBLIC nlohmann_json::nlohmann_json PRIVATE fmt::fmt-header-only chop_warnings ${CMAKE_DL_LIBS})
set_target_properties(chop PROPERTIES POSITION_INDEPENDENT_CODE ON)
