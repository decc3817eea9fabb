smawave_layer(analysis
  SOURCES fronts.cpp resolution.cpp xcorr.cpp
  DEPENDS rod
  LIBS GSL::gsl PkgConfig::FFTW3)
