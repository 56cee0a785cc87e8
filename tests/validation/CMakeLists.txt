# Validation tier: long runs against the study's flume and the comparisons the present solver
# does not yet pass (label `validation`, not part of the default suite; docs/validation.md;
# `cmake --build build --target tests_validation`, then `ctest --test-dir build -L validation`).
pierflow_add_test(NAME test_terrain_flume LABEL validation SOURCES test_terrain_flume.cpp
                  LIBS pierflow_driver TIMEOUT 1800)
