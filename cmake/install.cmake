# Install the library, its public headers and a CMake package so that
# find_package(chop) and target_link_libraries(app chop::chop) work.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS chop chop_warnings EXPORT chopTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/chop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/chop/detail FILES_MATCHING PATTERN "*.h")
if(CHOP_BUILD_TOOLS)
  install(TARGETS chop_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  # The server program that `chop serve` runs (tools/chop/serve_launcher.h); not on PATH.
  install(TARGETS chop_serve_tool RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/chop)
endif()
install(EXPORT chopTargets NAMESPACE chop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop)
configure_package_config_file(cmake/chopConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/chopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/chopConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/chopConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/chopConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop)
