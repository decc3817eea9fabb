smawave_add_test(test_validate SOURCES test_validate.cpp LABELS regression LIBS smawave_workflows TIMEOUT 120)
smawave_add_test(test_study SOURCES test_study.cpp LABELS regression LIBS smawave_workflows TIMEOUT 120)
