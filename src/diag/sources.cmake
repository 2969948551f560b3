# Sources of the diag stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/diagnostic.cpp
)
