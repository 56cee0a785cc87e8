# The build's identity (include/pierflow/version.hpp): the project version and the git commit it
# was built from, with its date. The commit is read again at every build (the target
# pierflow_build_info), not only when CMake configures, so that a result file never names a
# commit older than the build that wrote it.
set(PIERFLOW_BUILD_INFO_CPP "${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp")
set(PIERFLOW_BUILD_INFO_ARGS
  -DPIERFLOW_SOURCE_DIR=${PROJECT_SOURCE_DIR}
  -DPIERFLOW_VERSION=${PROJECT_VERSION}
  -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/build_info.cpp.in
  -DOUTPUT=${PIERFLOW_BUILD_INFO_CPP})
execute_process(COMMAND ${CMAKE_COMMAND} ${PIERFLOW_BUILD_INFO_ARGS}
                        -P ${PROJECT_SOURCE_DIR}/cmake/pierflow_build_info.cmake)
add_custom_target(pierflow_build_info
  COMMAND ${CMAKE_COMMAND} ${PIERFLOW_BUILD_INFO_ARGS}
          -P ${PROJECT_SOURCE_DIR}/cmake/pierflow_build_info.cmake
  BYPRODUCTS ${PIERFLOW_BUILD_INFO_CPP}
  COMMENT "pierflow: reading the git commit of the source tree"
  VERBATIM)

find_package(nlohmann_json 3 REQUIRED)
add_library(pierflow_version STATIC version.cpp ${PIERFLOW_BUILD_INFO_CPP})
add_dependencies(pierflow_version pierflow_build_info)
target_link_libraries(pierflow_version PUBLIC pierflow_options nlohmann_json::nlohmann_json
                      PRIVATE fmt::fmt)
