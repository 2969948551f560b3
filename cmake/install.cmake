# Install the library, its public headers and a CMake package so that
# find_package(chop) and target_link_libraries(app chop::chop) work. The component of each
# rule is the Debian package that holds it (cmake/package.cmake): dev is libchop-dev, and
# tool, for the rules that name none (the programs), is chop.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME tool)

install(TARGETS chop chop_warnings EXPORT chopTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/chop DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(DIRECTORY src/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/chop/detail COMPONENT dev FILES_MATCHING PATTERN "*.h")
if(CHOP_BUILD_TOOLS)
  install(TARGETS chop_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT chopTargets NAMESPACE chop:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop COMPONENT dev)
configure_package_config_file(cmake/chopConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/chopConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/chopConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/chopConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/chopConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/chop COMPONENT dev)
