smawave_add_test(test_calibrate SOURCES test_calibrate.cpp
  LABELS verification LIBS smawave_calibrate TIMEOUT 300)
