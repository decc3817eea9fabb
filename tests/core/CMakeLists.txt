smawave_add_test(test_core SOURCES test_units.cpp test_history.cpp LABELS unit LIBS smawave_core)
