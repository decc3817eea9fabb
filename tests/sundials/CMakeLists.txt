smawave_add_test(test_sundials SOURCES test_sundials.cpp LABELS unit LIBS smawave_sundials)
