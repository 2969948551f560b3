# Sources of the exec stage.
target_sources(chop PRIVATE
  ${CMAKE_CURRENT_LIST_DIR}/events.cpp
  ${CMAKE_CURRENT_LIST_DIR}/world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/requests.cpp
  ${CMAKE_CURRENT_LIST_DIR}/segment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/robots.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shared_world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fleet.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fleet_allocation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fleet_simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/fleet_bound.cpp
  ${CMAKE_CURRENT_LIST_DIR}/executive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/simulation.cpp
  ${CMAKE_CURRENT_LIST_DIR}/clairvoyant.cpp)
