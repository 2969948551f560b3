# Sources of the state stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/state.cpp
)
