smawave_add_test(test_mol_elastic SOURCES test_mol_elastic.cpp LABELS verification LIBS smawave_rod)
smawave_add_test(test_mol_niti SOURCES test_mol_niti.cpp LABELS verification LIBS smawave_rod)
