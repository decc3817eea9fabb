smawave_add_test(test_sundials SOURCES test_sundials.cpp LABELS unit LIBS smawave_sundials)
smawave_add_test(test_small_dense SOURCES test_small_dense.cpp LABELS unit LIBS smawave_sundials)
