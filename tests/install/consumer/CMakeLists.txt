# A project that uses an installed smawave, as a user's would (tests/install/CMakeLists.txt
# configures, builds and runs it against `cmake --install` of this build).
cmake_minimum_required(VERSION 3.25)
project(smawave_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(smawave 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE smawave::workflows)
target_compile_definitions(consumer PRIVATE SMAWAVE_DATA_DIR="${SMAWAVE_DATA_DIR}"
                                            SMAWAVE_PROGRAM="$<TARGET_FILE:smawave::smawave>")
