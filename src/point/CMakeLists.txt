smawave_layer(point
  SOURCES registry.cpp sundials_integrators.cpp batch.cpp task_local_nls.cpp stage_newton.cpp implicit_euler.cpp driver.cpp
  DEPENDS material
  LIBS SUNDIALS::arkode_shared SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
       SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared)
# CVODES (not CVODE): the calibrate layer integrates forward sensitivities with CVODES, and CVODE
# and CVODES export the same CVode* symbols, so the whole program links CVODES, which is a
# superset of CVODE with the same API (cvode/cvode.h calls resolve to it).
