smawave_layer(rod
  SOURCES run.cpp
  DEPENDS reference sundials)
# MPM and MOL each own their subdirectory and add their sources to this target.
add_subdirectory(mpm)
add_subdirectory(mol)
