# Sources of the lang stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/terms.cpp
  ${CMAKE_CURRENT_LIST_DIR}/builder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hddl_builder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hddl_pullup.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hddl_printer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/loader.cpp
  ${CMAKE_CURRENT_LIST_DIR}/printer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/checks.cpp
  ${CMAKE_CURRENT_LIST_DIR}/task_uses.cpp
  ${CMAKE_CURRENT_LIST_DIR}/jshop2_differences.cpp
)
