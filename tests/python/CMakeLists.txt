# The Python module's tests (tests/python/test_python.py, unittest), run by Debian's
# /usr/bin/python3 (numpy, matplotlib) with the module of this build tree.
if(NOT TARGET smawave_python)
  return()
endif()
add_test(NAME test_python COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_python.py -v
         WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
set_tests_properties(test_python PROPERTIES LABELS regression TIMEOUT 300
  ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SMAWAVE_BINARY=$<TARGET_FILE:smawave>;SMAWAVE_SOURCE_DIR=${PROJECT_SOURCE_DIR};MPLBACKEND=Agg")
