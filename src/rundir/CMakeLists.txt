# Run-directory stage (docs/running.md): the name of every file of a run directory (layout.hpp),
# the checks and clean-ups before a run writes one, and the lock of its one writer. Below the
# probes and the assessment, which write and read the files it names.
find_package(nlohmann_json 3 REQUIRED)

add_library(pierflow_rundir STATIC layout.cpp run_dir.cpp run_dir_lock.cpp)
target_link_libraries(pierflow_rundir
  PUBLIC pierflow_options pierflow_report pierflow_version nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
