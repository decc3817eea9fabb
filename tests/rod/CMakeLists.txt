# Rod-layer tests: the MPM rod (tests/rod/mpm) and the method-of-lines rod (tests/rod/mol),
# each directory optional so that either helper's tests build without the other's.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpm/CMakeLists.txt)
  add_subdirectory(mpm)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mol/CMakeLists.txt)
  add_subdirectory(mol)
endif()
