# The program: `pierflow_run` holds the run of one site (run.hpp) so that tests call it
# directly, with the assessment of a run directory (assess_dir.hpp) and the batch (batch.hpp);
# `pierflow` only parses the command line, one cmd_<name>.cpp per subcommand besides `run`.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_library(pierflow_run STATIC assess_dir.cpp batch.cpp calibration.cpp checkpoint.cpp documents.cpp
            guards.cpp plan.cpp progress.cpp run.cpp)
target_include_directories(pierflow_run PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pierflow_run
  PUBLIC pierflow_site pierflow_material pierflow_scene pierflow_probe pierflow_report
         pierflow_assess pierflow_pages pierflow_rundir
         nlohmann_json::nlohmann_json
  PRIVATE fmt::fmt)
# Part of the machine key of the throughput calibration (calibration.hpp).
target_compile_definitions(pierflow_run PRIVATE
  PIERFLOW_BUILD_DESCRIPTION="${PROJECT_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, native=${PIERFLOW_NATIVE}, avx2=${PIERFLOW_USE_AVX2}")

# Resolution studies (docs/accuracy.md); the plan model and its calibration are part of the run.
add_library(pierflow_study STATIC richardson.cpp study.cpp study_figures.cpp
            study_plot.cpp study_table.cpp)
target_include_directories(pierflow_study PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pierflow_study PUBLIC pierflow_run PRIVATE fmt::fmt)

add_executable(pierflow main.cpp cmd_assess.cpp cmd_batch.cpp cmd_compare.cpp cmd_plan.cpp
               cmd_study.cpp subcommand.cpp)
target_link_libraries(pierflow PRIVATE pierflow_run pierflow_study CLI11::CLI11 fmt::fmt)
