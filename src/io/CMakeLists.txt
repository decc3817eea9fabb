smawave_layer(io
  SOURCES budget.cpp output.cpp process.cpp run_files.cpp fields_hdf5.cpp
  DEPENDS analysis config
  LIBS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::headers CLI11::CLI11 Threads::Threads HDF5::HDF5)
execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} rev-parse --short HEAD
  OUTPUT_VARIABLE SMAWAVE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SMAWAVE_GIT_COMMIT)
  set(SMAWAVE_GIT_COMMIT unknown)
endif()
target_compile_definitions(smawave_io PRIVATE SMAWAVE_VERSION="${PROJECT_VERSION}"
  SMAWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SMAWAVE_GIT_COMMIT="${SMAWAVE_GIT_COMMIT}")
