smawave_layer(analysis
  SOURCES fronts.cpp measure.cpp metrics.cpp resolution.cpp xcorr.cpp
  DEPENDS rod
  LIBS GSL::gsl PkgConfig::FFTW3)
