target_sources(smawave_rod PRIVATE mol.cpp rod_system.cpp block_solver.cpp cell_newton.cpp steppers.cpp steppers_arkode.cpp steppers_cvode.cpp steppers_fixed.cpp ssp.cpp)
target_link_libraries(smawave_rod PUBLIC SUNDIALS::arkode_shared SUNDIALS::cvodes_shared
  SUNDIALS::nvecserial_shared SUNDIALS::sunlinsolspgmr_shared)
