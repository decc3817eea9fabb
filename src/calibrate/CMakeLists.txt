# Sensitivities (CVODES forward sensitivities of the point ODE, central differences of rod runs)
# and calibration (GSL nonlinear least squares on the exact reference). Above io: parameters are
# case keys set through the case loader's --set mechanism.
smawave_layer(calibrate
  SOURCES params.cpp quantities.cpp point_sens.cpp sensitivity.cpp calibrate.cpp
  DEPENDS workflows sundials
  LIBS GSL::gsl SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
