# cmake -DBUILD_DIR=... -DCONSUMER_DIR=... -DWORK_DIR=... [-DPYTHON=...] -P check_install.cmake
# Installs the build into WORK_DIR/prefix, then uses it as a user would: configures, builds and
# runs tests/install/consumer (find_package(smawave CONFIG REQUIRED)), runs the installed smawave
# from another folder (it must find its plot scripts under the prefix, not in the source tree)
# and imports the installed Python module.
function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err
                  WORKING_DIRECTORY ${WORK_DIR})
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "${what}: ok\n${out}")
  set(run_out "${out}${err}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(P ${WORK_DIR}/prefix)
run("cmake --install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${P})
foreach(f bin/smawave include/smawave/workflows/run.hpp lib/cmake/smawave/smawaveConfig.cmake
          lib/cmake/smawave/smawaveConfigVersion.cmake lib/cmake/smawave/smawaveTargets.cmake
          share/smawave/cases/fig10_three_wave.toml share/smawave/scripts/plot_run.py
          share/smawave/validation/suite.toml)
  if(NOT EXISTS ${P}/${f})
    message(FATAL_ERROR "not installed: ${P}/${f}")
  endif()
endforeach()
file(GLOB libs ${P}/lib*/libsmawave_*.a ${P}/lib/*/libsmawave_*.a)
list(LENGTH libs n)
if(n LESS 8)
  message(FATAL_ERROR "expected the 8 layer libraries under ${P}/lib, found: ${libs}")
endif()

run("configure the consumer" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${WORK_DIR}/build
    -DCMAKE_PREFIX_PATH=${P} -DCMAKE_BUILD_TYPE=Release)
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run("run the consumer" ${WORK_DIR}/build/consumer)

# The installed program, from a folder outside the source tree, without SMAWAVE_HOME.
run("installed smawave point" ${CMAKE_COMMAND} -E env --unset=SMAWAVE_HOME ${P}/bin/smawave point
    ${P}/share/smawave/cases/fig08_backbone.toml --set point.strain_max=0.01 --set output.plots=false
    --out ${WORK_DIR}/point -q)
file(READ ${WORK_DIR}/point/manifest.json manifest)
string(JSON data_dir GET "${manifest}" data_dir)
file(REAL_PATH ${P}/share/smawave want)
if(NOT data_dir STREQUAL want)
  message(FATAL_ERROR "the installed smawave takes its data from ${data_dir}, not ${want}")
endif()

if(PYTHON)
  file(GLOB_RECURSE init ${P}/__init__.py)
  list(FILTER init INCLUDE REGEX "/smawave/__init__.py$")
  list(LENGTH init n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "the Python package is not installed once under ${P}: ${init}")
  endif()
  get_filename_component(pkg ${init} DIRECTORY)
  get_filename_component(site ${pkg} DIRECTORY)
  run("import the installed module" ${CMAKE_COMMAND} -E env --unset=SMAWAVE_HOME PYTHONPATH=${site} ${PYTHON} -c
      "import smawave\nprint(smawave.__file__, smawave.data_dir())")
  if(NOT run_out MATCHES "${want}")
    message(FATAL_ERROR "the installed module does not use the installed data: ${run_out}")
  endif()
  string(FIND "${run_out}" "${site}" at)
  if(at LESS 0)
    message(FATAL_ERROR "imported another smawave module: ${run_out}")
  endif()
endif()
file(REMOVE_RECURSE ${WORK_DIR})
