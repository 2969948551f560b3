# The chop library, one folder per stage; each stage uses only the ones listed before it.
add_library(chop STATIC
  diag/diagnostic.cpp
  sexpr/reader.cpp
  lang/terms.cpp
  lang/builder.cpp
  lang/loader.cpp
  lang/printer.cpp
  lang/checks.cpp
  state/state.cpp
  logic/functions.cpp
  logic/values.cpp
  logic/engine.cpp
  search/task_network.cpp
  search/planner.cpp
  io/text_writer.cpp
)
add_library(chop::chop ALIAS chop)
target_include_directories(chop
  PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/chop/detail>)
target_compile_features(chop PUBLIC cxx_std_20)
target_link_libraries(chop PUBLIC nlohmann_json::nlohmann_json fmt::fmt PRIVATE chop_warnings ${CMAKE_DL_LIBS})
set_target_properties(chop PROPERTIES POSITION_INDEPENDENT_CODE ON)
