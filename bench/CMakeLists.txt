# Benchmark problem generators (see bench/run). Built when CHOP_BUILD_BENCH is on.
foreach(gen IN ITEMS gen_blocks gen_logistics gen_home gen_deep gen_transport gen_robot gen_rblocks)
  add_executable(${gen} gen/${gen}.cpp)
  target_link_libraries(${gen} PRIVATE chop_warnings)
endforeach()

# Priority planning: the four-task request and 1,000 requested tasks (bench/priority_bench.cpp).
find_package(benchmark REQUIRED)
add_executable(priority_bench priority_bench.cpp)
target_link_libraries(priority_bench PRIVATE chop::chop benchmark::benchmark chop_warnings)
target_compile_definitions(priority_bench PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CHOP_TOOL="$<TARGET_FILE:chop_tool>")
add_dependencies(priority_bench chop_tool)

# The optimal order of the requested tasks: time to the proven optimum, heuristic gap
# (bench/optimize_bench.cpp; prints a table).
add_executable(optimize_bench optimize_bench.cpp)
target_link_libraries(optimize_bench PRIVATE chop::chop chop_warnings)
target_include_directories(optimize_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/optimize)
target_compile_definitions(optimize_bench PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The executive: replanning per event and a 10,000-event run (bench/exec_bench.cpp).
add_executable(exec_bench exec_bench.cpp)
target_link_libraries(exec_bench PRIVATE chop::chop benchmark::benchmark chop_warnings)
target_compile_definitions(exec_bench PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The public API's time per plan, beside the same calls from Python (bench/python_overhead.py).
add_executable(api_bench api_bench.cpp)
target_link_libraries(api_bench PRIVATE chop::chop chop_warnings)

# The public executive's heap over 100,000 requests, with and without the retiring window
# (bench/executive_memory.cpp; chop serve's RSS over the network is in serve_bench).
add_executable(executive_memory executive_memory.cpp)
target_link_libraries(executive_memory PRIVATE chop::chop chop_warnings)
target_compile_definitions(executive_memory PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Seeded random mornings for the executive: the generator (gen_morning writes a problem
# and an events file) and the comparison of the policies with the clairvoyant yardstick
# over 1,000 mornings, with the time of one optimal replan (bench/morning_bench.cpp).
add_executable(gen_morning gen/gen_morning.cpp gen/morning.cpp)
target_link_libraries(gen_morning PRIVATE chop_warnings)
add_executable(morning_bench morning_bench.cpp gen/morning.cpp)
target_link_libraries(morning_bench PRIVATE chop::chop chop_warnings)
target_include_directories(morning_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_compile_definitions(morning_bench PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# chop serve under load over the loopback (bench/serve_bench.sh).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(Threads REQUIRED)
add_executable(serve_bench serve_bench.cpp)
find_package(OpenSSL 3 REQUIRED COMPONENTS SSL Crypto)  # the HTTPS client (CHOP_BENCH_TLS=1)
target_link_libraries(serve_bench PRIVATE PkgConfig::CPP_HTTPLIB OpenSSL::SSL OpenSSL::Crypto Threads::Threads chop_warnings)

# Several robots: 1,000 random care-home mornings with 1, 2 and 3 robots, chop's fleet
# policy against quickest-finish and the lower bound, every run replayed against the
# concurrency rule by the tests' independent checker; and the replan time with 3 robots
# and 30 open requests (bench/fleet_bench.cpp).
add_executable(fleet_bench fleet_bench.cpp gen/carehome.cpp)
target_link_libraries(fleet_bench PRIVATE chop::chop chop_warnings)
target_include_directories(fleet_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(fleet_bench PRIVATE CHOP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
