# chop serve: the API against its contract (docs/serve-api.yaml), refusals, tokens,
# leases and the journal; the crash tests (SIGKILL at random moments, 200 times, and 60
# times under concurrent clients); the
# live page in headless Chromium. Python 3 standard library, python3-yaml and
# python3-jsonschema; the page test uses node with puppeteer-core.
# The credentials and the roles' permissions, without the network.
if(TARGET chop_serve)
  chop_add_test(serve_credentials_test credentials_test.cpp)
  target_link_libraries(serve_credentials_test PRIVATE chop::serve)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  message(WARNING "python3 not found: the chop serve tests are not registered")
  return()
endif()
set(CHOP_SERVE_TEST_ENV "CHOP_TOOL=$<TARGET_FILE:chop_tool>;CHOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
add_test(NAME serve.api COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/api_test.py)
# Credentials and roles (the route x role x token table), the tokens file, HTTPS.
add_test(NAME serve.access COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/access_test.py)
# Over HTTPS with a robot's and a caregiver's credentials (serve.crash_concurrent runs over HTTP).
add_test(NAME serve.crash COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/crash_test.py --https)
# The group commit under SIGKILL: 8 clients submitting at once and a robot, 60 kills.
add_test(NAME serve.crash_concurrent COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/concurrent_crash_test.py)
set_tests_properties(serve.api serve.access serve.crash serve.crash_concurrent PROPERTIES ENVIRONMENT "${CHOP_SERVE_TEST_ENV}" SKIP_RETURN_CODE 77)
set_tests_properties(serve.crash serve.crash_concurrent PROPERTIES TIMEOUT 600)

# The live page in headless Chromium (puppeteer-core from tests/serve/browser/package-lock.json).
find_program(CHOP_NPM npm)
find_program(CHOP_NODE node)
if(CHOP_NPM AND CHOP_NODE)
  add_test(NAME serve.page
    COMMAND sh -c "${CHOP_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error && ${CHOP_NODE} page_test.js"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/browser)
  set_tests_properties(serve.page PROPERTIES ENVIRONMENT "${CHOP_SERVE_TEST_ENV};CHOP_SCREENSHOT=${PROJECT_BINARY_DIR}/serve-page.png" SKIP_RETURN_CODE 77 TIMEOUT 300
    # Alone: Chromium beside the ROS tests' roscore on two cores made its waits time out.
    RUN_SERIAL TRUE)
else()
  add_test(NAME serve.page COMMAND sh -c "echo 'skipped: node and npm are needed'; test \"$CI\" != true && exit 77")
  set_tests_properties(serve.page PROPERTIES SKIP_RETURN_CODE 77)
endif()

# examples/home-live end to end: the server, the worker, curl; the schedule equals chop run --journal.
find_program(CHOP_CURL curl)
if(CHOP_CURL)
  add_test(NAME serve.home_live COMMAND ${PROJECT_SOURCE_DIR}/examples/home-live/run.sh $<TARGET_FILE:chop_tool>)
  set_tests_properties(serve.home_live PROPERTIES TIMEOUT 300)
endif()
