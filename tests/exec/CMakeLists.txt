# Tests of the executive: the home morning scenario, the events and durations readers,
# and seeded random event sequences checked with the plan validator.
chop_add_test(exec_scenario_test scenario_test.cpp)
chop_add_test(exec_events_test events_test.cpp)
chop_add_test(exec_random_test random_test.cpp)
add_dependencies(exec_scenario_test chop_tool)
chop_add_test(exec_run_html_test run_html_test.cpp)
add_dependencies(exec_run_html_test chop_tool)
# The optimal order online, the clairvoyant yardstick and deadlines, on the example and
# on seeded random mornings from the bench generator.
chop_add_test(exec_online_order_test online_order_test.cpp ${PROJECT_SOURCE_DIR}/bench/gen/morning.cpp)
target_include_directories(exec_online_order_test PRIVATE ${PROJECT_SOURCE_DIR}/bench)
chop_add_test(exec_public_test public_executive_test.cpp)
add_dependencies(exec_online_order_test chop_tool)
# Several robots: the concurrency rule, the allocation, the public executive with robots,
# single-robot output unchanged (tests/exec/golden), every run replayed by fleet_replay.h.
chop_add_test(exec_fleet_test fleet_test.cpp)
add_dependencies(exec_fleet_test chop_tool)
