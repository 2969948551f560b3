# The public API of include/chop/, on top of every stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/session.cpp
  ${CMAKE_CURRENT_LIST_DIR}/priority.cpp
  ${CMAKE_CURRENT_LIST_DIR}/executive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/axis.cpp
)
