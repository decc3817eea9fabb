# Every dependency is a Debian 12 package (scripts/install-deps installs them), found here with
# find_package or pkg-config. Nothing is vendored and nothing is downloaded at configure time.
find_package(SUNDIALS 6.4 REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(GSL 2.7 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 2 REQUIRED)
find_package(fmt 9 REQUIRED)
# nlohmann-json3-dev: JSON output (summary.json, manifest.json) and reading it back in `validate`.
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# libhdf5-dev (serial): output.fields = "hdf5", the full fields of a run (src/io/fields_hdf5.cpp).
# FindHDF5 test-compiles a C program, so C is enabled for it (smawave itself is C++).
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)
