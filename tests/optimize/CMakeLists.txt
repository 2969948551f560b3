# Tests of the optimisation: the cheapest plans (--optimize cost) and the order of the
# requested tasks that keeps people waiting least (--order optimal).
chop_add_test(optimize_cost_test optimize_cost_test.cpp)
add_dependencies(optimize_cost_test chop_tool)
chop_add_test(optimize_order_test optimize_order_test.cpp)
add_dependencies(optimize_order_test chop_tool)
target_compile_definitions(optimize_order_test PRIVATE CHOP_OPTIMIZE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_compile_definitions(optimize_cost_test PRIVATE CHOP_OPTIMIZE_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
