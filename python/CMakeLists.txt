# The Python module `smawave` (pybind11 from Debian's pybind11-dev, for Debian's /usr/bin/python3,
# where python3-numpy and python3-matplotlib live). From the build tree:
#   PYTHONPATH=build/release/python /usr/bin/python3 -c "import smawave; print(smawave.version())"
# Installed under PREFIX/${SMAWAVE_PYTHON_INSTALL_DIR}/smawave.
if(NOT SMAWAVE_BUILD_PYTHON)
  return()
endif()
if(SMAWAVE_SANITIZE)
  # An ASan-instrumented extension cannot be loaded by an uninstrumented python3.
  message(STATUS "SMAWAVE_SANITIZE: the Python module is not built")
  return()
endif()
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for (Debian's)")
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 CONFIG)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "pybind11-dev or python3-dev not found: the Python module is not built")
  return()
endif()
# Debian's python3 has PREFIX/lib/python3.X/dist-packages on its path for the default prefix
# /usr/local, so `sudo cmake --install build/release` needs no PYTHONPATH.
set(SMAWAVE_PYTHON_INSTALL_DIR lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages CACHE STRING
    "Where the Python package is installed, relative to the prefix")

pybind11_add_module(smawave_python MODULE NO_EXTRAS module.cpp)  # NO_EXTRAS: no LTO pass at link
target_link_libraries(smawave_python PRIVATE smawave_workflows)
target_compile_options(smawave_python PRIVATE ${SMAWAVE_WARNINGS})
set(SMAWAVE_PYTHON_DIR ${PROJECT_BINARY_DIR}/python/smawave)
set_target_properties(smawave_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY ${SMAWAVE_PYTHON_DIR})
# The pure-Python part beside the extension, so that PYTHONPATH=build/release/python imports it.
add_custom_command(TARGET smawave_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/smawave/__init__.py
          ${SMAWAVE_PYTHON_DIR}/__init__.py)
set_property(TARGET smawave_python APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/smawave/__init__.py)
install(TARGETS smawave_python LIBRARY DESTINATION ${SMAWAVE_PYTHON_INSTALL_DIR}/smawave)
install(FILES smawave/__init__.py DESTINATION ${SMAWAVE_PYTHON_INSTALL_DIR}/smawave)
