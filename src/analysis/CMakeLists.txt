smawave_layer(analysis
  SOURCES fronts.cpp
  DEPENDS rod
  LIBS GSL::gsl PkgConfig::FFTW3)
