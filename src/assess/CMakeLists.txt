# Assessment stage: reads a run directory (never the solver) and derives the loads, empirical
# cross-checks, vacuum zone, deposit, regime, risk and recommendations (docs/assessment.md).
find_package(nlohmann_json 3 REQUIRED)

add_library(pierflow_assess STATIC
  assess_run.cpp
  assessment_json.cpp
  footprint.cpp
  loads.cpp
  reach.cpp
  resolution.cpp
  rules.cpp
  run_record.cpp
  signal.cpp
  vacuum_zone.cpp
  verdict.cpp)
target_link_libraries(pierflow_assess
  PUBLIC pierflow_options pierflow_report pierflow_rundir pierflow_site pierflow_version
         nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
