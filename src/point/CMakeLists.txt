smawave_layer(point
  SOURCES registry.cpp sundials_integrators.cpp batch.cpp task_local_nls.cpp stage_newton.cpp implicit_euler.cpp driver.cpp
  DEPENDS material
  LIBS SUNDIALS::arkode_shared SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
       SUNDIALS::sunmatrixband_shared SUNDIALS::sunlinsolband_shared)
