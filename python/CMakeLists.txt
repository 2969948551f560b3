# The Python module `chop`: a package folder holding __init__.py, the stubs and the
# extension _chop, built into ${PROJECT_BINARY_DIR}/python so that
#   PYTHONPATH=build/release/python python3 -c "import chop"
# works from the build tree, and installed by `cmake --install` into the prefix's
# site-packages (dist-packages on Debian), CHOP_PYTHON_INSTALL_DIR.
set(CHOP_PYTHON_PACKAGE_DIR ${PROJECT_BINARY_DIR}/python/chop)

pybind11_add_module(chop_python MODULE NO_EXTRAS chop_module.cpp)
target_link_libraries(chop_python PRIVATE chop::chop chop_warnings)
# pybind11 hides its symbols; the library is static and position-independent.
set_target_properties(chop_python PROPERTIES
  OUTPUT_NAME _chop
  LIBRARY_OUTPUT_DIRECTORY ${CHOP_PYTHON_PACKAGE_DIR})

set(chop_python_files __init__.py __init__.pyi py.typed)
foreach(f ${chop_python_files})
  configure_file(chop/${f} ${CHOP_PYTHON_PACKAGE_DIR}/${f} COPYONLY)
endforeach()

# The prefix-relative folder Python reads packages from: lib/python3.X/site-packages,
# or dist-packages for Debian's Python.
if(NOT CHOP_PYTHON_INSTALL_DIR)
  execute_process(
    COMMAND ${Python3_EXECUTABLE} -c
      "import os, sysconfig; p = sysconfig.get_path('platlib', 'posix_prefix', vars={'platbase': '@', 'base': '@'}); d = 'dist-packages' if 'dist-packages' in sysconfig.get_path('platlib') else 'site-packages'; print(os.path.relpath(os.path.join(os.path.dirname(p), d), '@'))"
    OUTPUT_VARIABLE chop_python_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(CHOP_PYTHON_INSTALL_DIR ${chop_python_site} CACHE PATH "Where cmake --install puts the chop Python package, relative to the prefix")
endif()
install(TARGETS chop_python LIBRARY DESTINATION ${CHOP_PYTHON_INSTALL_DIR}/chop)
foreach(f ${chop_python_files})
  install(FILES chop/${f} DESTINATION ${CHOP_PYTHON_INSTALL_DIR}/chop)
endforeach()
# The Debian package python3-chop (cmake/package.cmake) installs into /usr, where Debian's
# Python reads packaged modules from lib/python3/dist-packages (not the python3.X folder
# it reads under /usr/local).
install(TARGETS chop_python LIBRARY DESTINATION lib/python3/dist-packages/chop COMPONENT python EXCLUDE_FROM_ALL)
foreach(f ${chop_python_files})
  install(FILES chop/${f} DESTINATION lib/python3/dist-packages/chop COMPONENT python EXCLUDE_FROM_ALL)
endforeach()

# Not with the sanitizers: a plain python3 cannot import an extension built with them
# (it would need libasan preloaded into the interpreter).
if(CHOP_BUILD_TESTS AND TARGET chop_tool AND NOT CHOP_SANITIZE)
  # pytest's exit code 5 (no test collected) is a failure like any other non-zero one.
  add_test(NAME python.pytest
    COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${PROJECT_BINARY_DIR}/python PYTHONDONTWRITEBYTECODE=1
            CHOP_TOOL=$<TARGET_FILE:chop_tool> CHOP_SHARED_DIR=${CHOP_SHARED_DIR} CHOP_SOURCE_DIR=${PROJECT_SOURCE_DIR}
            CHOP_BINARY_DIR=${PROJECT_BINARY_DIR} CHOP_PYTHON_INSTALL_DIR=${CHOP_PYTHON_INSTALL_DIR} CMAKE_COMMAND=${CMAKE_COMMAND}
            ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(python.pytest PROPERTIES TIMEOUT 900)
  add_dependencies(chop_python chop_tool)
endif()
