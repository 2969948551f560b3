# The chop tool, and its server program chop-serve: `chop serve` runs chop-serve in its
# place (serve_launcher.h), so that chop itself loads no HTTP or TLS library
# (tests/tool/server_program_test.cpp). In the build tree chop-serve sits beside chop;
# installed, in ${CMAKE_INSTALL_LIBEXECDIR}/chop (cmake/install.cmake).
#
# The subcommands are in object libraries of their own, so that tests parse command lines
# with the same definitions as the programs: chop_tool_commands the planner's (and the
# command-line front, cli.cpp), chop_serve_commands `chop serve`'s.
find_package(tomlplusplus 3 REQUIRED)
add_library(chop_tool_commands OBJECT cli.cpp common.cpp check_command.cpp plan_command.cpp validate_command.cpp priority_options.cpp
  run_command.cpp convert_command.cpp)
target_link_libraries(chop_tool_commands PUBLIC chop::chop chop::journal CLI11::CLI11 ${CMAKE_DL_LIBS} PRIVATE chop_warnings)
target_include_directories(chop_tool_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(chop_tool_commands PRIVATE CHOP_VERSION="${PROJECT_VERSION}")

add_library(chop_serve_commands OBJECT serve_command.cpp serve_config.cpp)
target_link_libraries(chop_serve_commands PUBLIC chop_tool_commands chop::serve tomlplusplus::tomlplusplus PRIVATE chop_warnings)

add_executable(chop_tool main.cpp serve_launcher.cpp)
set_target_properties(chop_tool PROPERTIES OUTPUT_NAME chop RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(chop_tool PRIVATE chop_tool_commands chop_warnings)
# Plugins (--plugin) call chop's own functions (chop::Value).
set_target_properties(chop_tool PROPERTIES ENABLE_EXPORTS ON)
# The C++ runtime linked into chop: the dynamic loader's relocation of libstdc++.so was
# most of what remained of chop's start-up (docs/performance.md, start-up). chop exports
# its symbols (above), so a plugin's own libstdc++.so binds to chop's copy. Not with the
# sanitizers, which replace operator new and delete in the shared runtime.
include(CMakeDependentOption)
cmake_dependent_option(CHOP_STATIC_LIBSTDCXX "Link libstdc++ and libgcc statically into the chop tool (faster start)" ON "NOT CHOP_SANITIZE" OFF)
if(CHOP_STATIC_LIBSTDCXX)
  target_link_options(chop_tool PRIVATE -static-libstdc++ -static-libgcc)
endif()

add_executable(chop_serve_tool serve_main.cpp)
set_target_properties(chop_serve_tool PROPERTIES OUTPUT_NAME chop-serve RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} ENABLE_EXPORTS ON)
target_link_libraries(chop_serve_tool PRIVATE chop_tool_commands chop_serve_commands chop_warnings)
# Whatever runs `chop serve` from the build tree (tests, benches, the man pages) needs both.
add_dependencies(chop_tool chop_serve_tool)

# chop looks for chop-serve beside itself, then at this path relative to its own folder.
file(RELATIVE_PATH chop_server_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/chop)
set_source_files_properties(serve_launcher.cpp PROPERTIES COMPILE_DEFINITIONS
  "CHOP_SERVER_NAME=\"chop-serve\";CHOP_SERVER_FROM_BINDIR=\"${chop_server_from_bindir}\"")
