# The config layer: case files (TOML) into a typed Scene, the case schema per table, the one
# TOML reader. Above rod, because the schema's choices come from the registries of every family
# (point integrators, Butcher tables, presets, MOL integrators and limiters, MPM variants, rod
# solvers, backbones), and the rod solver registry lives with the solvers it runs; below
# analysis and io, which read scenes but never TOML. The Scene itself stays in the scene layer
# (below the solvers, which read it); config fills it.
smawave_layer(config
  SOURCES toml.cpp builders.cpp keys_material.cpp keys_rod.cpp keys_solver.cpp keys_output.cpp schema.cpp load.cpp
  DEPENDS rod
  LIBS tomlplusplus::tomlplusplus fmt::fmt)
