smawave_layer(core
  SOURCES error.cpp history.cpp progress.cpp
  LIBS fmt::fmt)
