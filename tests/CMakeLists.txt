# smawave_add_test(NAME SOURCES ... LABELS ... [LIBS ...] [TIMEOUT s] [ARGS ...])
# One Boost.Test executable per call, registered with CTest under its labels
# (unit, verification, regression, slow).
function(smawave_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "SOURCES;LABELS;LIBS;ARGS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} Boost::unit_test_framework)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    SMAWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SMAWAVE_BINARY="$<TARGET_FILE:smawave>")
  add_test(NAME ${name} COMMAND ${name} ${T_ARGS})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  if(SMAWAVE_SANITIZE)
    math(EXPR T_TIMEOUT "${T_TIMEOUT} * 8")  # instrumented code runs several times slower
  endif()
  set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

foreach(layer core sundials material point scene reference rod config analysis io workflows calibrate cli fuzz install python layout)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/CMakeLists.txt)
    add_subdirectory(${layer})
  endif()
endforeach()
