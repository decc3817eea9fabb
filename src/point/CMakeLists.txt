smawave_layer(point
  SOURCES registry.cpp sundials_integrators.cpp batch.cpp stage_newton.cpp stage_nls.cpp implicit_euler.cpp driver.cpp
  DEPENDS material sundials
  LIBS SUNDIALS::arkode_shared SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
       SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared)
# The SUNDIALS owners, flag checks, callback guard and task-local nonlinear solver come from the
# sundials layer (src/sundials, which says why the program links CVODES and not CVODE).
