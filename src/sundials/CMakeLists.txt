# The SUNDIALS boundary (issue #16): one set of RAII owners, one flag check, one callback
# exception capture, and the task-local nonlinear-solver shell, for src/point, src/rod/mol and
# src/calibrate. CVODES (not CVODE): the calibrate layer integrates forward sensitivities with
# CVODES, and CVODE and CVODES export the same CVode* symbols, so the whole program links
# CVODES, a superset of CVODE with the same API (cvode/cvode.h calls resolve to it).
smawave_layer(sundials
  SOURCES sundials.cpp task_local_nls.cpp serial_ops.cpp small_dense_ls.cpp
  DEPENDS core
  LIBS SUNDIALS::arkode_shared SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
       SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared)
