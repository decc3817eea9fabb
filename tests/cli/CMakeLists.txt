smawave_add_test(test_cli SOURCES test_cli.cpp LABELS unit regression LIBS smawave_io)
add_dependencies(test_cli smawave)
smawave_add_test(test_bad_input SOURCES test_bad_input.cpp LABELS unit LIBS smawave_io)
add_dependencies(test_bad_input smawave)
smawave_add_test(test_hardening SOURCES test_hardening.cpp LABELS unit regression LIBS smawave_io)
add_dependencies(test_hardening smawave)
smawave_add_test(test_outputs SOURCES test_outputs.cpp LABELS regression LIBS smawave_io)
add_dependencies(test_outputs smawave)
# output.fields = "hdf5" read back with h5py (python3-h5py): Debian's python3, not one earlier in PATH.
find_program(SMAWAVE_SYSTEM_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME test_fields_hdf5
  COMMAND ${SMAWAVE_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_fields_hdf5.py $<TARGET_FILE:smawave> ${PROJECT_SOURCE_DIR})
set_tests_properties(test_fields_hdf5 PROPERTIES LABELS "regression" TIMEOUT 300)
# Optional: fields.xmf opened by ParaView's XDMF Reader, where pvbatch is installed (Debian's
# paraview and python3-paraview; not in scripts/install-deps).
find_program(SMAWAVE_PVBATCH pvbatch)
if(SMAWAVE_PVBATCH)
  add_test(NAME test_fields_paraview
    COMMAND ${SMAWAVE_PVBATCH} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_fields.py $<TARGET_FILE:smawave> ${PROJECT_SOURCE_DIR})
  set_tests_properties(test_fields_paraview PROPERTIES LABELS "regression" TIMEOUT 300)
endif()
