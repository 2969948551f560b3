add_library(chop_test_plugin MODULE plugins/jshop2_examples.cpp)
target_include_directories(chop_test_plugin PRIVATE ${PROJECT_SOURCE_DIR}/include)
set_target_properties(chop_test_plugin PROPERTIES PREFIX "" OUTPUT_NAME jshop2_examples LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)
