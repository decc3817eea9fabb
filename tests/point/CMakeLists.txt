smawave_add_test(test_point
  SOURCES test_integrators.cpp test_driver.cpp test_semi_implicit.cpp
  LABELS unit verification LIBS smawave_point)
smawave_add_test(test_point_batch
  SOURCES test_batch.cpp
  LABELS unit verification LIBS smawave_point)
smawave_add_test(test_point_stiff
  SOURCES test_return_map_stiff.cpp test_rescue_stiff.cpp
  LABELS unit verification LIBS smawave_point)
