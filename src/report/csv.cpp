#include "pierflow/report/csv.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "text_table.hpp"

namespace pierflow::report {
namespace {

std::filesystem::path partial_of(const std::filesystem::path& path) {
  std::filesystem::path partial = path;
  partial += ".partial";
  return partial;
}

// Validates before any file is created, so that a bad call leaves nothing behind.
std::vector<std::string> checked(std::vector<std::string> columns,
                                 std::span<const std::string> comments) {
  for (const std::string& comment : comments) detail::check_comment(comment);
  if (columns.empty()) throw std::invalid_argument("CSV series needs at least one column");
  for (std::size_t j = 0; j < columns.size(); ++j) {
    detail::check_column_name(columns[j]);
    if (std::find(columns.begin(), columns.begin() + static_cast<std::ptrdiff_t>(j), columns[j]) !=
        columns.begin() + static_cast<std::ptrdiff_t>(j)) {
      throw std::invalid_argument(fmt::format("CSV column '{}' appears twice", columns[j]));
    }
  }
  return columns;
}

}  // namespace

CsvSeriesWriter::CsvSeriesWriter(std::filesystem::path path, std::vector<std::string> columns,
                                 std::span<const std::string> comments)
    : columns_(checked(std::move(columns), comments)),
      file_(path, partial_of(path), OnAbandon::keep_temporary) {
  fmt::memory_buffer head;
  for (const std::string& comment : comments) {
    fmt::format_to(fmt::appender(head), "# {}\n", comment);
  }
  fmt::format_to(fmt::appender(head), "{}\n", fmt::join(columns_, ","));
  file_.stream().write(head.data(), static_cast<std::streamsize>(head.size()));
  bytes_ = head.size();
  // The header is on disk before the first sample, so even an early stop leaves a valid table.
  file_.flush();
}

std::optional<std::uintmax_t> CsvSeriesWriter::continuable_bytes(
    const std::filesystem::path& path) {
  std::error_code ec;
  const std::filesystem::path partial = partial_of(path);
  const std::uintmax_t size =
      std::filesystem::file_size(std::filesystem::exists(partial, ec) ? partial : path, ec);
  if (ec) return std::nullopt;
  return size;
}

namespace {

AtomicFile continued(const std::filesystem::path& path, std::uintmax_t bytes) {
  const std::filesystem::path partial = partial_of(path);
  std::error_code ec;
  if (!std::filesystem::exists(partial, ec) && std::filesystem::exists(path, ec)) {
    std::filesystem::rename(path, partial);
  } else if (std::filesystem::exists(path, ec)) {
    std::filesystem::remove(path);  // an older commit; the partial file is further on
  }
  return AtomicFile::resume(path, partial, bytes, OnAbandon::keep_temporary);
}

}  // namespace

CsvSeriesWriter::CsvSeriesWriter(std::filesystem::path path, std::vector<std::string> columns,
                                 Position position)
    : columns_(checked(std::move(columns), {})),
      file_(continued(path, position.bytes)),
      rows_(position.rows),
      bytes_(position.bytes) {}

void CsvSeriesWriter::append(std::span<const double> row) {
  if (row.size() != columns_.size()) {
    throw std::invalid_argument(fmt::format("{}: row of {} values for {} columns", path().string(),
                                            row.size(), columns_.size()));
  }
  fmt::memory_buffer line;
  detail::append_row(line, row);
  // One write per row: the file buffer never splits a write of up to 64 KiB, so the `.partial`
  // file only ever ends in a complete row.
  file_.stream().write(line.data(), static_cast<std::streamsize>(line.size()));
  ++rows_;
  bytes_ += line.size();
}

void CsvSeriesWriter::append(std::initializer_list<double> row) {
  append(std::span<const double>(row.begin(), row.size()));
}

void CsvSeriesWriter::flush() {
  file_.flush();
}

void CsvSeriesWriter::sync() {
  file_.sync();
}

void CsvSeriesWriter::commit() {
  file_.commit();
}

std::span<const double> CsvSeries::column(std::string_view name) const {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    throw std::out_of_range(fmt::format("series has no column '{}'", name));
  }
  return columns[static_cast<std::size_t>(it - names.begin())];
}

CsvSeries read_csv_series(const std::filesystem::path& path) {
  const std::string content = read_file(path);
  const detail::Lines lines = detail::split_lines(content);
  if (lines.data.empty()) {
    throw std::runtime_error(fmt::format("{}: no header line", path.string()));
  }
  CsvSeries series;
  for (const detail::Line& comment : lines.comments) series.comments.emplace_back(comment.text);
  const detail::Line& header = lines.data.front();
  for (const std::string_view name : detail::split_fields(header.text)) {
    if (name.empty()) {
      throw std::runtime_error(
          fmt::format("{}:{}: empty column name in the header", path.string(), header.number));
    }
    series.names.emplace_back(name);
  }
  series.columns.resize(series.names.size());
  for (auto& column : series.columns) column.reserve(lines.data.size() - 1);
  for (std::size_t i = 1; i < lines.data.size(); ++i) {
    const std::vector<double> row = detail::parse_row(lines.data[i], series.names.size(), path);
    for (std::size_t j = 0; j < row.size(); ++j) series.columns[j].push_back(row[j]);
  }
  return series;
}

}  // namespace pierflow::report
