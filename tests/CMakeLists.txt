# Tests, one folder per area; each folder's CMakeLists.txt registers its own tests
# with chop_add_test().
find_package(GTest REQUIRED)
include(GoogleTest)

# The JSHOP2 examples live outside the project (their license is unknown); tests that
# read them look here and report themselves skipped when it is absent. Every skip goes
# through CHOP_SKIP() (support/skip.h), which fails instead when CI=true.
set(CHOP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Folder with the shared JSHOP2 examples")

function(chop_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE chop::chop GTest::gtest GTest::gtest_main chop_warnings)
  # support/skip.h and the other helpers shared by every area.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    CHOP_SHARED_DIR="${CHOP_SHARED_DIR}"
    CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CHOP_BINARY_DIR="${PROJECT_BINARY_DIR}"
    CHOP_TOOL="$<TARGET_FILE:chop_tool>"
    CHOP_TEST_PLUGIN="$<TARGET_FILE:chop_test_plugin>")
  gtest_discover_tests(${name} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60)
endfunction()

add_library(chop_test_plugin MODULE plugins/jshop2_examples.cpp)
target_include_directories(chop_test_plugin PRIVATE ${PROJECT_SOURCE_DIR}/include)
set_target_properties(chop_test_plugin PROPERTIES PREFIX "" OUTPUT_NAME jshop2_examples LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/plugins)

foreach(area sexpr lang hddl search priority optimize io exec tool soak serve package)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

# find_package(chop) from an installed copy (not with sanitizers: the consumer is a plain build).
if(NOT CHOP_SANITIZE)
  add_test(NAME consumer.find_package
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/consumer
            -DWORK=${PROJECT_BINARY_DIR}/consumer-test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
endif()
