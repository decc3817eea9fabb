smawave_add_test(test_xcorr SOURCES test_xcorr.cpp LABELS unit LIBS smawave_analysis)
smawave_add_test(test_fronts SOURCES test_fronts.cpp LABELS unit LIBS smawave_analysis)
smawave_add_test(test_measure SOURCES test_measure.cpp LABELS unit LIBS smawave_analysis)
