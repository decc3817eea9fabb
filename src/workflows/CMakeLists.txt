# The workflows: what each subcommand does, from the loaded scene to the files (run, point,
# validate, study). Above io (writers) and analysis (measuring); below calibrate and the CLI.
smawave_layer(workflows
  SOURCES run.cpp
          validate/plan.cpp validate/jobs.cpp validate/table.cpp validate/report.cpp
          study/common.cpp study/point.cpp study/rod.cpp study/work_precision.cpp study/stability.cpp
  DEPENDS io
  LIBS fmt::fmt nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus)
