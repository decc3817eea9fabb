smawave_add_test(test_io SOURCES test_case.cpp LABELS unit LIBS smawave_io)
