smawave_add_test(test_calibrate SOURCES test_calibrate.cpp
  LABELS verification LIBS smawave_calibrate TIMEOUT 300)
smawave_add_test(test_calibrate_cli SOURCES test_calibrate_cli.cpp
  LABELS unit regression LIBS smawave_io TIMEOUT 120)
add_dependencies(test_calibrate_cli smawave)
