# Benchmarks (Google Benchmark, installed on the machine as libbenchmark-dev). Not tests:
# speed is measured here and written down in docs/performance.md.
find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "Google Benchmark not found: benchmarks are not built")
  return()
endif()
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src IN LISTS bench_sources)
  get_filename_component(n ${src} NAME_WE)
  add_executable(${n} ${src})
  target_link_libraries(${n} PRIVATE smawave_io benchmark::benchmark)
  target_compile_definitions(${n} PRIVATE SMAWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()
