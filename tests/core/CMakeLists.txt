smawave_add_test(test_core SOURCES test_units.cpp test_history.cpp test_text.cpp test_small_lu.cpp test_sampling.cpp LABELS unit LIBS smawave_core)
