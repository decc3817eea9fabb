smawave_layer(core
  SOURCES error.cpp history.cpp progress.cpp task_pool.cpp text.cpp
  LIBS fmt::fmt Threads::Threads)
