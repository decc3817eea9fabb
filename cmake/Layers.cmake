# smawave_layer(NAME SOURCES ... DEPENDS ... LIBS ...)
# Defines the static library smawave_NAME. DEPENDS lists lower layers (by short name); linking
# to a higher layer is impossible because its target does not exist yet when this one is defined.
# Every layer is installed and exported as smawave::NAME (cmake/Install.cmake). The order
# (CMakeLists.txt adds them so, lowest first; docs/architecture.md says what each may touch):
#   core -> sundials -> material -> point -> scene -> reference -> rod -> config -> analysis -> io
#   -> workflows -> calibrate -> cli
# config sits above rod because the case schema reads every family's registry, and those live
# with what they make or run (point integrators in point, rod solvers and their variants in rod).
# sundials (the RAII owners, flag checks and callback guard of every SUNDIALS user) depends on core
# only; point, rod and calibrate reach SUNDIALS through it.
set(SMAWAVE_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
function(smawave_layer name)
  cmake_parse_arguments(L "" "" "SOURCES;DEPENDS;LIBS" ${ARGN})
  add_library(smawave_${name} STATIC ${L_SOURCES})
  add_library(smawave::${name} ALIAS smawave_${name})
  set_target_properties(smawave_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(smawave_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # PIC: the layers link into the Python module (a shared object); no semantic interposition so
  # that calls inside a layer still inline as they do in the executable.
  target_compile_options(smawave_${name} PRIVATE ${SMAWAVE_WARNINGS} -fno-semantic-interposition)
  foreach(dep IN LISTS L_DEPENDS)
    if(NOT TARGET smawave_${dep})
      message(FATAL_ERROR "layer ${name} depends on ${dep}, which is not a lower layer")
    endif()
    target_link_libraries(smawave_${name} PUBLIC smawave_${dep})
  endforeach()
  target_link_libraries(smawave_${name} PUBLIC ${L_LIBS})
  if(SMAWAVE_SANITIZE)
    target_compile_options(smawave_${name} PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(smawave_${name} PUBLIC -fsanitize=address,undefined)
  endif()
  install(TARGETS smawave_${name} EXPORT smawaveTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()
