smawave_layer(io
  SOURCES case.cpp
  DEPENDS analysis
  LIBS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_definitions(smawave_io PRIVATE SMAWAVE_VERSION="${PROJECT_VERSION}"
  SMAWAVE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
