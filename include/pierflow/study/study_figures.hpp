#pragma once
// Where `pierflow study` gets the figures it compares across a ladder: read from each finished
// run directory (the pipeline is one-way; nothing here sees the solver).
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace pierflow::study {

struct StudyFigure {
  std::string name;     // column name, unit in the name (`peak_load_N`)
  std::string meaning;  // one line for the tables
};

class FigureSource {
 public:
  virtual ~FigureSource() = default;
  virtual std::vector<StudyFigure> figures() const = 0;
  // The value of each of figures() for one finished run; nothing where the run gives none.
  // Throws std::runtime_error naming the file for a run directory it cannot read.
  struct Read {
    std::vector<std::optional<double>> values;
    std::string pier;  // whose figures they are (the run's governing pier); empty: none
  };
  virtual Read read(const std::filesystem::path& run_dir) const = 0;
};

// The assessment's figures of the governing pier: filtered and raw peak load, static load,
// vacuum-zone length, deposit depth at the pier (study_figures.cpp).
std::unique_ptr<FigureSource> default_figure_source();

}  // namespace pierflow::study
