smawave_layer(reference
  SOURCES reference.cpp
  DEPENDS scene
  LIBS GSL::gsl)
