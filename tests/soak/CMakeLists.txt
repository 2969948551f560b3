# The planner fuzzed against its own oracles: a seeded generator of random domains and
# problems, the checks, a bounded GoogleTest run, and chop_soak for long campaigns.
add_library(chop_soak_lib STATIC generator.cpp oracles.cpp)
target_link_libraries(chop_soak_lib PUBLIC chop::chop PRIVATE chop_warnings)
chop_add_test(soak_test soak_test.cpp)
target_link_libraries(soak_test PRIVATE chop_soak_lib)
add_executable(chop_soak soak_main.cpp)
target_link_libraries(chop_soak PRIVATE chop_soak_lib chop_warnings)
# A planner that keeps its state between calls plans as one that builds each afresh.
chop_add_test(soak_reuse_test reuse_test.cpp)
target_link_libraries(soak_reuse_test PRIVATE chop_soak_lib)
