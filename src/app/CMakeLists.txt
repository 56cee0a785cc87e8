# The program: `pierflow` only parses the command line (main.cpp, one cmd_<name>.cpp per
# subcommand besides `run`) and hands the work to the stages: the run of a site, `assess` and
# the batch (pierflow_driver), `plan` and `study` (pierflow_plan, pierflow_study).
find_package(CLI11 REQUIRED)

add_executable(pierflow main.cpp cmd_assess.cpp cmd_batch.cpp cmd_compare.cpp cmd_plan.cpp
               cmd_study.cpp subcommand.cpp)
target_link_libraries(pierflow PRIVATE pierflow_driver pierflow_study CLI11::CLI11 fmt::fmt)
