# Sources of the io stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/text_writer.cpp
)
