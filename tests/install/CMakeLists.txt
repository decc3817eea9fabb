# The export cannot rot: `cmake --install` of this build into a temporary prefix, then a consumer
# project built against it with find_package(smawave CONFIG REQUIRED) (check_install.cmake).
set(python "")
if(TARGET smawave_python)
  set(python ${Python3_EXECUTABLE})
endif()
add_test(NAME test_install
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/work -DPYTHON=${python} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_install.cmake)
set_tests_properties(test_install PROPERTIES LABELS regression TIMEOUT 300)
