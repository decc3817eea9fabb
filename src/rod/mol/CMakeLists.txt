target_sources(smawave_rod PRIVATE mol.cpp)
