smawave_layer(core
  SOURCES error.cpp history.cpp progress.cpp text.cpp
  LIBS fmt::fmt)
