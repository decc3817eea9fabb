smawave_add_test(test_mpm_elastic SOURCES test_mpm_elastic.cpp LABELS verification LIBS smawave_rod)
smawave_add_test(test_mpm_fig10 SOURCES test_mpm_fig10.cpp LABELS regression LIBS smawave_io)
