# Writes the build's identity (docs/running.md, "Version"): the project version and the git commit
# of the source tree with its date, or "unknown" outside a git checkout. Run as a script
# (cmake -P) at configure time and again at every build by the target pierflow_build_info, so
# that a new commit reaches the program without a reconfigure. configure_file() rewrites OUTPUT
# only when its text changes: an unchanged commit recompiles nothing.
#
# In: PIERFLOW_SOURCE_DIR, PIERFLOW_VERSION, TEMPLATE, OUTPUT.
set(PIERFLOW_GIT_COMMIT "unknown")
set(PIERFLOW_GIT_DATE "unknown")
set(PIERFLOW_GIT_MODIFIED "false")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PIERFLOW_SOURCE_DIR}" rev-parse --verify HEAD
                  RESULT_VARIABLE commit_result OUTPUT_VARIABLE commit
                  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(commit_result EQUAL 0 AND commit MATCHES "^[0-9a-f]+$")
    set(PIERFLOW_GIT_COMMIT "${commit}")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PIERFLOW_SOURCE_DIR}" log -1 --format=%cI HEAD
                    RESULT_VARIABLE date_result OUTPUT_VARIABLE date
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(date_result EQUAL 0 AND NOT date STREQUAL "")
      set(PIERFLOW_GIT_DATE "${date}")
    endif()
    # Tracked files changed since that commit: the build is not the commit's alone.
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${PIERFLOW_SOURCE_DIR}" status --porcelain
                            --untracked-files=no
                    RESULT_VARIABLE status_result OUTPUT_VARIABLE status
                    OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    if(status_result EQUAL 0 AND NOT status STREQUAL "")
      set(PIERFLOW_GIT_MODIFIED "true")
    endif()
  endif()
endif()
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
