# Sources of the sexpr stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/reader.cpp
)
