smawave_add_test(test_material
  SOURCES test_model.cpp test_tensor.cpp
  LABELS unit LIBS smawave_material)
