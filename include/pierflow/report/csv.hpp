#pragma once
// Time series as CSV: optional `# ` comment lines, one header line naming every column with its
// unit (`t_s,Fx_N,Fy_N,Fz_N,v_impact_m_s`), then one line of numbers per sample. Numbers are the
// shortest decimal form that reads back to the same double; non-finite values are `nan`, `inf`
// and `-inf`.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/report/atomic_file.hpp"

namespace pierflow::report {

// Streams a series during a run: rows go to `<path>.partial` as they are appended, whole lines
// at a time, and commit() renames the finished file to `path`. A run that stops without
// commit() leaves the `.partial` file in place, readable up to its last complete line.
class CsvSeriesWriter {
 public:
  // `columns`: names with units; non-empty, without `,`, quotes, line breaks or a leading `#`.
  // `comments`: lines written before the header as `# <text>` (e.g. what the series is).
  CsvSeriesWriter(std::filesystem::path path, std::vector<std::string> columns,
                  std::span<const std::string> comments = {});

  // Where a series stood, to continue it after a restart: its rows and the bytes of its file.
  struct Position {
    std::size_t rows = 0;
    std::uintmax_t bytes = 0;
  };
  // Continues the series at `position` (taken from position() of a writer with these columns):
  // `<path>.partial` keeps its first position.bytes bytes and the rest is cut off. A series
  // already committed to `path` is moved back to `<path>.partial` first. Throws
  // std::system_error when neither file holds position.bytes bytes.
  CsvSeriesWriter(std::filesystem::path path, std::vector<std::string> columns, Position position);
  // The bytes the file that such a continuation starts from holds (`<path>.partial` if it
  // exists, else `path`); nothing when neither exists. Changes nothing.
  static std::optional<std::uintmax_t> continuable_bytes(const std::filesystem::path& path);

  // One sample: exactly one value per column.
  void append(std::span<const double> row);
  void append(std::initializer_list<double> row);
  // Makes the rows appended so far visible in the `.partial` file (no fsync).
  void flush();
  // flush() and fsync: the rows so far survive a crash.
  void sync();
  // Completes the file: fsync and rename `<path>.partial` to `path`. No append afterwards.
  void commit();

  const std::vector<std::string>& columns() const { return columns_; }
  std::size_t rows() const { return rows_; }
  Position position() const { return {rows_, bytes_}; }
  const std::filesystem::path& path() const { return file_.target(); }
  const std::filesystem::path& partial_path() const { return file_.temporary(); }

 private:
  std::vector<std::string> columns_;
  AtomicFile file_;
  std::size_t rows_ = 0;
  std::uintmax_t bytes_ = 0;
};

// A series read back: column names as in the header, values by column.
struct CsvSeries {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;  // columns[j][i]: column j, row i
  std::vector<std::string> comments;         // text of the `#` lines, without the `# ` prefix

  std::size_t rows() const { return columns.empty() ? 0 : columns.front().size(); }
  // The column with this exact name; throws std::out_of_range naming it if absent.
  std::span<const double> column(std::string_view name) const;
};

// Reads a series written by CsvSeriesWriter (or any comma-separated table of numbers with one
// header line). Lines starting with `#` and blank lines are skipped wherever they are. Throws
// std::runtime_error naming `path:line` for a malformed row, std::system_error if unreadable.
CsvSeries read_csv_series(const std::filesystem::path& path);

}  // namespace pierflow::report
