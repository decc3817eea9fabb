# The mutation fuzzer: a short run under the unit label, a long one under slow.
smawave_add_test(test_fuzz SOURCES test_fuzz.cpp LABELS unit LIBS smawave_io ARGS --log_level=message -- 40 1 TIMEOUT 600)
add_dependencies(test_fuzz smawave)
add_test(NAME test_fuzz_long COMMAND test_fuzz --log_level=message -- 300 2)
set_tests_properties(test_fuzz_long PROPERTIES LABELS slow TIMEOUT 1800 WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
