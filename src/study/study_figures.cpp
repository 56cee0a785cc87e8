#include "pierflow/study/study_figures.hpp"

#include "pierflow/assess/assessment.hpp"

namespace pierflow::study {

namespace {

// The figures of the assessment stage (docs/assessment.md; include/pierflow/assess/assessment.hpp)
// for the governing pier (the one with the largest filtered peak load).
class AssessmentFigures final : public FigureSource {
 public:
  std::vector<StudyFigure> figures() const override {
    return {
        {"peak_load_N",
         "peak of the low-pass filtered streamwise force on the impact face (assessment)"},
        {"peak_raw_load_N", "peak of the unfiltered streamwise force on the impact face"},
        {"static_load_N",
         "static load of the settled deposit on the impact face; none when it has not settled"},
        {"net_peak_load_N", "peak of the filtered net streamwise force on the whole pier"},
        {"net_static_load_N", "static net load on the whole pier; none when it has not settled"},
        {"vacuum_length_m", "largest length of the dry wake behind the pier"},
        {"deposit_depth_at_pier_m", "final deposit thickness next to the pier"},
    };
  }

  Read read(const std::filesystem::path& run_dir) const override {
    assess::RunRecord record = assess::load_run(run_dir);
    if (record.piers.empty()) return {std::vector<std::optional<double>>(figures().size()), {}};
    const assess::Assessment a = assess::assess_run(std::move(record));
    const assess::PierAssessment& p = a.main();
    std::optional<double> peak, peak_raw, net_peak;
    if (p.loads.reached) peak = p.loads.peak_N, peak_raw = p.loads.peak_raw_N;
    if (p.net_loads.reached) net_peak = p.net_loads.peak_N;
    return {{peak, peak_raw, p.loads.static_N, net_peak, p.net_loads.static_N,
             p.vacuum.max_length_m, p.deposit.depth_at_pier_m},
            p.pier.label};
  }
};

}  // namespace

std::unique_ptr<FigureSource> default_figure_source() {
  return std::make_unique<AssessmentFigures>();
}

}  // namespace pierflow::study
