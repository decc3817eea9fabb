smawave_add_test(test_reference_unit SOURCES test_backbone.cpp test_riemann.cpp
  LABELS unit LIBS smawave_reference TIMEOUT 60)
smawave_add_test(test_reference_verification SOURCES test_front_tracking.cpp test_run_reference.cpp
  LABELS verification LIBS smawave_reference TIMEOUT 120)
