smawave_add_test(test_io SOURCES test_case.cpp LABELS unit LIBS smawave_io)
smawave_add_test(test_validate SOURCES test_validate.cpp LABELS regression LIBS smawave_io TIMEOUT 120)
smawave_add_test(test_study SOURCES test_study.cpp LABELS regression LIBS smawave_io TIMEOUT 120)
smawave_add_test(test_fields_hdf5_writer SOURCES test_fields_hdf5.cpp LABELS unit LIBS smawave_io)
