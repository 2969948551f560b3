# The chop tool as a program: `chop serve` runs the server program chop-serve, and the
# planner's subcommands load no HTTP or TLS library.
chop_add_test(tool_server_program_test server_program_test.cpp)
target_compile_definitions(tool_server_program_test PRIVATE CHOP_SERVE_PROGRAM="$<TARGET_FILE:chop_serve_tool>")
add_dependencies(tool_server_program_test chop_tool)
