smawave_add_test(test_io SOURCES test_case.cpp LABELS unit LIBS smawave_io)
smawave_add_test(test_fields_hdf5_writer SOURCES test_fields_hdf5.cpp LABELS unit LIBS smawave_io)
