smawave_add_test(test_xcorr SOURCES test_xcorr.cpp LABELS unit LIBS smawave_analysis)
