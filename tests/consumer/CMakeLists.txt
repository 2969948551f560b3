# A project that uses an installed chop through find_package, as a user's would.
cmake_minimum_required(VERSION 3.25)
project(chop_consumer LANGUAGES CXX)
find_package(chop REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE chop::chop)
