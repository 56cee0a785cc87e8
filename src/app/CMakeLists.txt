# The program: `pierflow` only parses the command line (main.cpp, one cmd_<name>.cpp per
# subcommand besides `run`), installs the stop signal's handlers (stop_signal.cpp) and hands the
# work to the stages: the run of a site, `assess`, `compare` and the batch (pierflow_driver),
# `plan` and `study` (pierflow_study, with the cost model of pierflow_plan below the driver).
find_package(CLI11 REQUIRED)

add_executable(pierflow main.cpp cmd_assess.cpp cmd_batch.cpp cmd_compare.cpp cmd_plan.cpp
               cmd_study.cpp stop_signal.cpp subcommand.cpp)
target_link_libraries(pierflow PRIVATE pierflow_driver pierflow_study CLI11::CLI11 fmt::fmt)
