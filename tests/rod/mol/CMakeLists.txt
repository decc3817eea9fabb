smawave_add_test(test_mol_elastic SOURCES test_mol_elastic.cpp LABELS verification LIBS smawave_rod)
smawave_add_test(test_mol_niti SOURCES test_mol_niti.cpp LABELS verification LIBS smawave_rod)
smawave_add_test(test_mol_ssp SOURCES test_mol_ssp.cpp LABELS verification LIBS smawave_rod)
target_include_directories(test_mol_ssp PRIVATE ${PROJECT_SOURCE_DIR}/src/rod/mol)  # ssp.hpp
smawave_add_test(test_mol_cell_newton SOURCES test_mol_cell_newton.cpp LABELS verification LIBS smawave_rod)
