# chop serve: the API against its contract (docs/serve-api.yaml), refusals, tokens,
# leases and the journal; the crash tests (SIGKILL at random moments, 200 times, and 60
# times under concurrent clients, 25 times with three robots' workers); the
# live page in headless Chromium. Python 3 standard library, python3-yaml and
# python3-jsonschema; the page test uses node with puppeteer-core.
# The credentials and the roles' permissions, without the network.
if(TARGET chop_serve)
  chop_add_test(serve_credentials_test credentials_test.cpp)
  target_link_libraries(serve_credentials_test PRIVATE chop::serve)
endif()

find_package(Python3 COMPONENTS Interpreter)
if(NOT Python3_Interpreter_FOUND)
  chop_add_skip_test(serve.api "python3 is needed for the chop serve tests")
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
# Several robots under SIGKILL over HTTPS: three robot workers (robot credentials) and a
# caregiver, 25 kills (bench/serve_fleet_crash.sh runs 250 over HTTP and HTTPS).
add_test(NAME serve.crash_fleet COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/fleet_crash_test.py --https --kills 25 --submits 40)
set_tests_properties(serve.api serve.access serve.crash serve.crash_concurrent serve.crash_fleet PROPERTIES ENVIRONMENT "${CHOP_SERVE_TEST_ENV}" SKIP_RETURN_CODE 77)
set_tests_properties(serve.crash serve.crash_concurrent serve.crash_fleet PROPERTIES TIMEOUT 600)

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
  # The page with three robots (examples/carehome): a lane per robot, the robot of each request.
  add_test(NAME serve.fleet_page
    COMMAND sh -c "${CHOP_NPM} ci --prefer-offline --no-audit --no-fund --loglevel=error && ${CHOP_NODE} fleet_page_test.js"
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/browser)
  set_tests_properties(serve.fleet_page PROPERTIES ENVIRONMENT "${CHOP_SERVE_TEST_ENV};CHOP_FLEET_SCREENSHOT=${PROJECT_BINARY_DIR}/serve-fleet-page.png"
    SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
else()
  chop_add_skip_test(serve.page "node and npm are needed for the live page test")
endif()

# examples/home-live end to end: the server, the worker, curl; the schedule equals chop run --journal.
find_program(CHOP_CURL curl)
if(CHOP_CURL)
  add_test(NAME serve.home_live COMMAND ${PROJECT_SOURCE_DIR}/examples/home-live/run.sh $<TARGET_FILE:chop_tool>)
  set_tests_properties(serve.home_live PROPERTIES TIMEOUT 300)
  # examples/carehome-live: three robots' workers over HTTPS, curl with a caregiver's token.
  add_test(NAME serve.carehome_live COMMAND ${PROJECT_SOURCE_DIR}/examples/carehome-live/run.sh $<TARGET_FILE:chop_tool>)
  set_tests_properties(serve.carehome_live PROPERTIES TIMEOUT 300)
else()
  chop_add_skip_test(serve.home_live "curl is needed for the home-live example")
  chop_add_skip_test(serve.carehome_live "curl is needed for the carehome-live example")
endif()

# Durability proved: chop serve under an LD_PRELOAD shim that logs the journal's writes,
# flushes and the replies (journal_shim.cpp), and each SIGKILL made a power cut that drops
# or tears what no flush covered (docs/serve.md). bench/power_cut_soak.sh runs 500 and more.
add_library(chop_journal_shim MODULE journal_shim.cpp)
target_link_libraries(chop_journal_shim PRIVATE chop_warnings ${CMAKE_DL_LIBS})
add_test(NAME serve.power_cut COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/power_cut_test.py)
# 40 cuts; 20 with the sanitizers, whose server starts several times slower.
if(CHOP_SANITIZE)
  set(chop_power_cuts 20)
else()
  set(chop_power_cuts 40)
endif()
set_tests_properties(serve.power_cut PROPERTIES
  ENVIRONMENT "${CHOP_SERVE_TEST_ENV};CHOP_JOURNAL_SHIM=$<TARGET_FILE:chop_journal_shim>;CHOP_POWER_CUTS=${chop_power_cuts}"
  SKIP_RETURN_CODE 77 TIMEOUT 600)
