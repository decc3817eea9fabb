target_sources(smawave_rod PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/mpm.cpp)
# The threads of the particle passes (solver.threads): std::thread workers (team.hpp).
target_link_libraries(smawave_rod PRIVATE Threads::Threads)
