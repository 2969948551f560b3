# The chop tool, and its server program chop-serve: `chop serve` runs chop-serve in its
# place (serve_launcher.h), so that chop itself loads no HTTP or TLS library
# (tests/tool/server_program_test.cpp). In the build tree chop-serve sits beside chop; installed, in
# ${CMAKE_INSTALL_LIBEXECDIR}/chop (cmake/install.cmake).
add_library(chop_cli STATIC cli.cpp common.cpp)
target_link_libraries(chop_cli PUBLIC chop::chop CLI11::CLI11 PRIVATE chop_warnings ${CMAKE_DL_LIBS})

add_executable(chop_tool main.cpp check_command.cpp plan_command.cpp validate_command.cpp priority_options.cpp run_command.cpp convert_command.cpp serve_launcher.cpp)
set_target_properties(chop_tool PROPERTIES OUTPUT_NAME chop RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(chop_tool PRIVATE chop_cli chop::journal chop_warnings)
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

add_executable(chop_serve_tool serve_main.cpp serve_command.cpp)
set_target_properties(chop_serve_tool PROPERTIES OUTPUT_NAME chop-serve RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} ENABLE_EXPORTS ON)
target_link_libraries(chop_serve_tool PRIVATE chop_cli chop::serve chop_warnings)
# Whatever runs `chop serve` from the build tree (tests, benches) needs both.
add_dependencies(chop_tool chop_serve_tool)

# chop looks for chop-serve beside itself, then at this path relative to its own folder.
file(RELATIVE_PATH chop_server_from_bindir ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBEXECDIR}/chop)
set_source_files_properties(serve_launcher.cpp PROPERTIES COMPILE_DEFINITIONS
  "CHOP_SERVER_NAME=\"chop-serve\";CHOP_SERVER_FROM_BINDIR=\"${chop_server_from_bindir}\"")
