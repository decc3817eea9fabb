smawave_layer(core
  SOURCES error.cpp history.cpp
  LIBS fmt::fmt)
