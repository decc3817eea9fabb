smawave_layer(reference
  SOURCES backbone.cpp riemann.cpp front_tracking.cpp reference.cpp registry.cpp
  DEPENDS scene
  LIBS GSL::gsl)
