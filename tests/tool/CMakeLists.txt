# The tool's command lines, parsed with its own subcommand definitions: chop serve --config.
chop_add_test(tool_serve_config_test serve_config_test.cpp)
target_link_libraries(tool_serve_config_test PRIVATE chop_tool_commands chop_serve_commands)
add_dependencies(tool_serve_config_test chop_tool)
# The chop tool as a program: `chop serve` runs the server program chop-serve, and the
# planner's subcommands load no HTTP or TLS library.
chop_add_test(tool_server_program_test server_program_test.cpp)
target_compile_definitions(tool_server_program_test PRIVATE CHOP_SERVE_PROGRAM="$<TARGET_FILE:chop_serve_tool>")
add_dependencies(tool_server_program_test chop_tool)
