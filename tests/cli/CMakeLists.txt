smawave_add_test(test_cli SOURCES test_cli.cpp LABELS unit regression LIBS smawave_io)
add_dependencies(test_cli smawave)
