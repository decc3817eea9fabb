smawave_layer(material
  SOURCES model.cpp presets.cpp tensor.cpp
  DEPENDS core
  LIBS Eigen3::Eigen)
