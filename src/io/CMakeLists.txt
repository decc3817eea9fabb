smawave_layer(io
  SOURCES budget.cpp output.cpp process.cpp run_files.cpp fields_hdf5.cpp
  DEPENDS analysis config
  LIBS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json Boost::headers CLI11::CLI11 Threads::Threads HDF5::HDF5)
# The commit the binary is built from, at every build (cmake/GitCommit.cmake): manifest.json and
# the reports record it.
set(SMAWAVE_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/smawave_git_commit.hpp)
add_custom_target(smawave_git_commit
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${SMAWAVE_GIT_HEADER}
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${SMAWAVE_GIT_HEADER}
  COMMENT "" VERBATIM)
add_dependencies(smawave_io smawave_git_commit)
target_include_directories(smawave_io PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(smawave_io PRIVATE SMAWAVE_VERSION="${PROJECT_VERSION}"
  SMAWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
