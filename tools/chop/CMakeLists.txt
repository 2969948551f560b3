# The subcommands in an object library of their own, so that tests parse command lines
# with the same definitions as the tool; main.cpp maps their outcomes to exit codes.
find_package(tomlplusplus 3 REQUIRED)
add_library(chop_tool_commands OBJECT common.cpp check_command.cpp plan_command.cpp validate_command.cpp priority_options.cpp
  run_command.cpp serve_command.cpp serve_config.cpp convert_command.cpp)
target_link_libraries(chop_tool_commands PUBLIC chop::chop chop::serve CLI11::CLI11 tomlplusplus::tomlplusplus ${CMAKE_DL_LIBS} PRIVATE chop_warnings)
target_include_directories(chop_tool_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

add_executable(chop_tool main.cpp)
set_target_properties(chop_tool PROPERTIES OUTPUT_NAME chop RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(chop_tool PRIVATE chop_tool_commands chop_warnings)
target_compile_definitions(chop_tool PRIVATE CHOP_VERSION="${PROJECT_VERSION}")
set_target_properties(chop_tool PROPERTIES ENABLE_EXPORTS ON)
