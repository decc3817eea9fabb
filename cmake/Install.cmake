# cmake --install BUILD --prefix P: the smawave executable, the headers, the layer libraries,
# the cases, the plotting scripts and the validation suite, with a CMake package:
#   find_package(smawave CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE smawave::workflows)   # or any lower layer: smawave::io, ...
# smawave::smawave is the executable. The data (cases/, scripts/, validation/) go to
# P/share/smawave, where an installed smawave finds them (io::source_dir()).
include(CMakePackageConfigHelpers)
set(SMAWAVE_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/smawave)
set(SMAWAVE_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/smawave)

install(TARGETS smawave EXPORT smawaveTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/smawave DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY cases validation DESTINATION ${SMAWAVE_INSTALL_DATADIR})
install(FILES scripts/plot_point.py scripts/plot_run.py scripts/plot_study.py scripts/plot_sensitivity.py
        scripts/plot_calibration.py
        DESTINATION ${SMAWAVE_INSTALL_DATADIR}/scripts)
install(EXPORT smawaveTargets NAMESPACE smawave:: DESTINATION ${SMAWAVE_INSTALL_CMAKEDIR})

configure_package_config_file(cmake/smawaveConfig.cmake.in ${PROJECT_BINARY_DIR}/smawaveConfig.cmake
  INSTALL_DESTINATION ${SMAWAVE_INSTALL_CMAKEDIR} PATH_VARS SMAWAVE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/smawaveConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/smawaveConfig.cmake ${PROJECT_BINARY_DIR}/smawaveConfigVersion.cmake
        DESTINATION ${SMAWAVE_INSTALL_CMAKEDIR})
