# Tests, one folder per area; each folder's CMakeLists.txt registers its own tests
# with chop_add_test().
find_package(GTest REQUIRED)
include(GoogleTest)

# The JSHOP2 examples live outside the project (their license is unknown); tests that
# read them look here and report themselves skipped when it is absent. Every skip goes
# through the helper of its language, which fails instead when CI=true: CHOP_SKIP()
# (support/skip.h), skip() (support/skip.py, skip.js) and support/skip.sh;
# skip_lint_test.py fails when a test skips another way.
set(CHOP_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "Folder with the shared JSHOP2 examples")

# A test whose prerequisite this build lacks: registered anyway, it reports itself skipped
# through support/skip.sh, which fails instead under CI=true (where nothing may be missing).
function(chop_add_skip_test name why)
  add_test(NAME ${name} COMMAND sh ${PROJECT_SOURCE_DIR}/tests/support/skip.sh "${why}")
  set_tests_properties(${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()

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

# Every skip goes through its language's helper (support/skip_lint_test.py).
find_package(Python3 COMPONENTS Interpreter QUIET)
if(Python3_Interpreter_FOUND)
  add_test(NAME tests.skip_lint COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/support/skip_lint_test.py)
  set_tests_properties(tests.skip_lint PROPERTIES ENVIRONMENT "CHOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
else()
  chop_add_skip_test(tests.skip_lint "python3 is needed for the skip lint")
endif()

foreach(area sexpr lang hddl state search priority optimize io exec tool soak serve package)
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
