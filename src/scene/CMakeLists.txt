smawave_layer(scene
  SOURCES scene.cpp
  DEPENDS point)
