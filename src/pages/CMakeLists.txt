# Pages for people: the per-run report (HTML with inline SVG, Markdown), the comparison of runs
# and the batch index. Formats an assessment; no solver dependency.
add_library(pierflow_pages STATIC compare.cpp figures.cpp run_report.cpp summary_rows.cpp)
target_link_libraries(pierflow_pages PUBLIC pierflow_assess pierflow_report pierflow_rundir PRIVATE fmt::fmt)
