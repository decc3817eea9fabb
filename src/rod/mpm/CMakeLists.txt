target_sources(smawave_rod PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mpm.cpp)
