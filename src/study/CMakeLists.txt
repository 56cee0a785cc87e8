# Accuracy stage (docs/accuracy.md), in two libraries so that the links run one way:
# pierflow_plan, the cost of a run before it is made (plan.hpp) and its throughput calibration
# (calibration.hpp), which the driver prints and guards with before a run starts (below the
# driver); pierflow_study, above the driver, which it builds scenes and runs through: the plan of
# every resolution of a site (site_plan.hpp, `pierflow plan`) and the resolution study, a ladder
# of runs with the Richardson extrapolation of their figures, its tables and its plot.
add_library(pierflow_plan STATIC calibration.cpp plan.cpp)
target_link_libraries(pierflow_plan PUBLIC pierflow_scene pierflow_probe pierflow_report
                      PRIVATE fmt::fmt)
# Part of the machine key of the throughput calibration (calibration.hpp).
target_compile_definitions(pierflow_plan PRIVATE
  PIERFLOW_BUILD_DESCRIPTION="${PROJECT_VERSION}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}, ${CMAKE_BUILD_TYPE}, native=${PIERFLOW_NATIVE}, avx2=${PIERFLOW_USE_AVX2}")

add_library(pierflow_study STATIC richardson.cpp site_plan.cpp study.cpp study_figures.cpp
            study_plot.cpp study_table.cpp)
target_link_libraries(pierflow_study PUBLIC pierflow_driver PRIVATE fmt::fmt)
