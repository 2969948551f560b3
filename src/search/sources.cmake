# Sources of the search stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/task_network.cpp
  ${CMAKE_CURRENT_LIST_DIR}/planner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/validator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/decomposition_check.cpp
  ${CMAKE_CURRENT_LIST_DIR}/plan_names.cpp
  ${CMAKE_CURRENT_LIST_DIR}/completeness.cpp
  ${CMAKE_CURRENT_LIST_DIR}/memory_use.cpp
  ${CMAKE_CURRENT_LIST_DIR}/recursion.cpp
  ${CMAKE_CURRENT_LIST_DIR}/reachability.cpp
)
# The search loop is compiled twice (with and without the search additions); GCC's unit
# growth limit would otherwise stop inlining the task network's accessors into both.
set_source_files_properties(${CMAKE_CURRENT_LIST_DIR}/planner.cpp PROPERTIES COMPILE_OPTIONS "--param=inline-unit-growth=100")
