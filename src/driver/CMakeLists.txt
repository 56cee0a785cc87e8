# Driver stage (docs/running.md): the run of one site from its file to a finished run directory
# (run.hpp), so that tests call it directly; the guards before a run starts, its progress, its
# checkpoints, the documents it writes, the assessment of a run directory (assess_dir.hpp), the
# comparison of run directories (compare.hpp) and the batch (batch.hpp).
find_package(nlohmann_json 3 REQUIRED)

add_library(pierflow_driver STATIC assess_dir.cpp batch.cpp checkpoint.cpp compare.cpp
            documents.cpp guards.cpp progress.cpp run.cpp run_session.cpp)
target_link_libraries(pierflow_driver
  PUBLIC pierflow_site pierflow_material pierflow_scene pierflow_probe pierflow_report
         pierflow_assess pierflow_pages pierflow_rundir pierflow_plan
         nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
