smawave_add_test(test_sizes SOURCES test_sizes.cpp LABELS unit)
target_compile_definitions(test_sizes PRIVATE SMAWAVE_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
