# Benchmarks: built with the project, never run by the test suite (docs/performance.md).
add_executable(bench_dam_break bench_dam_break.cpp)
target_link_libraries(bench_dam_break PRIVATE pierflow_sph pierflow_scene pierflow_driver pierflow_study)
