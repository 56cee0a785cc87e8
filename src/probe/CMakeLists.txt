# Probe stage: pier loads and impact velocity series, particle snapshots, deposit maps.
add_library(pierflow_probe STATIC deposit.cpp pier_loads.cpp pier_sampler.cpp snapshot_writer.cpp)
target_link_libraries(pierflow_probe PUBLIC pierflow_sph pierflow_scene pierflow_report pierflow_rundir PRIVATE fmt::fmt)
