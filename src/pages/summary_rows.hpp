#pragma once
// The key figures of a run as label/value text, shared by the report, the comparison and the
// batch index (not installed).
#include <string>
#include <vector>

#include "pierflow/assess/assessment.hpp"

namespace pierflow::pages::detail {

struct Row {
  std::string label;
  std::string value;
};

// Peak, static and amplification on the impact face and on the whole pier, base shear,
// overturning moment, resultant heights, cross-check band, vacuum zone, deposit, run-up,
// regime, risk: the same rows, in the same order, for every run (a series of format 1 shows "-"
// where it has no figure).
std::vector<Row> key_rows(const assess::Assessment& a);

// The inputs of the run, grouped: geometry (channel and piers), material, bridge data and the
// settings, as the run recorded them (the reports' input echo).
struct EchoRow {
  std::string group;  // geometry | material | bridge | settings
  std::string label;
  std::string value;
};
std::vector<EchoRow> input_rows(const assess::Assessment& a);

// " [unresolved: rests on ...]" where a figure rests on an unresolved quantity; "" otherwise.
std::string unresolved_mark(const std::string& note);

// One line per unresolved quantity of the governing pier: "the flow depth at the pier, 0.9 dx,
// below the 2 dx needed: Fr, Re ... rest on it"; empty when every one is resolved.
std::vector<std::string> unresolved_lines(const assess::PierAssessment& p);

// "peak 49.9 N simulated (characteristic), design 67.4 N (x 1.35)"-style rows of the design loads.
std::vector<Row> design_rows(const assess::PierAssessment& p);

// "not settled: <reason>" or the static load with its window.
std::string static_text(const assess::LoadFigures& L);
// "peak on the impact face" or "peak on the whole pier" (what PierAssessment::loads is).
std::string load_name(const assess::PierAssessment& p);
// "1.23 m" or "-".
std::string optional_number(const std::optional<double>& v, const char* unit);
std::string number(double v, const char* unit);  // 3 significant digits and the unit
std::string optional_time(const std::optional<double>& t_s, const char* none);

}  // namespace pierflow::pages::detail
