smawave_add_test(test_point
  SOURCES test_integrators.cpp test_driver.cpp test_semi_implicit.cpp
  LABELS unit verification LIBS smawave_point)
