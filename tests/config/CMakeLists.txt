smawave_add_test(test_config SOURCES test_registries.cpp LABELS unit LIBS smawave_config)
