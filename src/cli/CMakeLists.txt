add_executable(smawave main.cpp)
set_target_properties(smawave PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(smawave PRIVATE smawave_calibrate CLI11::CLI11 Threads::Threads)
target_compile_options(smawave PRIVATE ${SMAWAVE_WARNINGS})
