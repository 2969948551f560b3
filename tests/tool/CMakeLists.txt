# The tool's command lines, parsed with its own subcommand definitions: chop serve --config.
chop_add_test(tool_serve_config_test serve_config_test.cpp)
target_link_libraries(tool_serve_config_test PRIVATE chop_tool_commands)
add_dependencies(tool_serve_config_test chop_tool)
