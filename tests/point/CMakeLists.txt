smawave_add_test(test_point
  SOURCES test_integrators.cpp test_driver.cpp
  LABELS unit verification LIBS smawave_point)
