target_sources(smawave_rod PRIVATE mpm.cpp)
