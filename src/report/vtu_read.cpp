#include "pierflow/report/vtu_read.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "pierflow/report/atomic_file.hpp"

namespace pierflow::report {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::string_view what) {
  throw std::runtime_error(fmt::format("{}: {}", path.string(), what));
}

// Value of attribute `name` in the tag text `tag` (`name="value"`), or empty.
std::string_view attribute(std::string_view tag, std::string_view name) {
  std::size_t at = 0;
  while ((at = tag.find(name, at)) != std::string_view::npos) {
    const bool starts = at == 0 || tag[at - 1] == ' ' || tag[at - 1] == '\n' || tag[at - 1] == '\t';
    const std::size_t eq = at + name.size();
    if (starts && eq + 1 < tag.size() && tag[eq] == '=' && tag[eq + 1] == '"') {
      const std::size_t end = tag.find('"', eq + 2);
      if (end == std::string_view::npos) return {};
      return tag.substr(eq + 2, end - eq - 2);
    }
    at = eq;
  }
  return {};
}

int base64_value(char c) {
  if (c >= 'A' && c <= 'Z') return c - 'A';
  if (c >= 'a' && c <= 'z') return c - 'a' + 26;
  if (c >= '0' && c <= '9') return c - '0' + 52;
  if (c == '+') return 62;
  if (c == '/') return 63;
  return -1;
}

// Decodes base64 text (blanks ignored, padding allowed at the end).
std::vector<unsigned char> decode_base64(std::string_view text, const std::filesystem::path& path) {
  std::vector<unsigned char> out;
  out.reserve(text.size() * 3 / 4);
  std::uint32_t buffer = 0;
  int bits = 0;
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    if (c == '=') break;
    const int v = base64_value(c);
    if (v < 0) fail(path, "invalid base64 character in a DataArray");
    buffer = (buffer << 6) | static_cast<std::uint32_t>(v);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xff));
    }
  }
  return out;
}

template <typename T>
void convert(const unsigned char* data, std::size_t count, std::vector<double>& out) {
  out.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    T v;
    std::memcpy(&v, data + i * sizeof(T), sizeof(T));
    out[i] = static_cast<double>(v);
  }
}

std::size_t type_size(std::string_view type) {
  if (type == "Float64") return 8;
  if (type == "Float32" || type == "UInt32" || type == "Int32") return 4;
  if (type == "UInt16") return 2;
  if (type == "UInt8") return 1;
  return 0;
}

VtuArray decode_array(std::string_view tag, std::string_view body,
                      const std::filesystem::path& path) {
  VtuArray array;
  array.type = std::string(attribute(tag, "type"));
  const std::string_view components = attribute(tag, "NumberOfComponents");
  array.components = components.empty() ? 1 : std::stoul(std::string(components));
  if (attribute(tag, "format") != "binary") fail(path, "only binary DataArrays are read");
  const std::size_t size = type_size(array.type);
  if (size == 0) fail(path, fmt::format("unsupported DataArray type '{}'", array.type));
  const std::vector<unsigned char> bytes = decode_base64(body, path);
  if (bytes.size() < 4) fail(path, "DataArray without its byte count");
  std::uint32_t count_bytes;
  std::memcpy(&count_bytes, bytes.data(), 4);
  if (bytes.size() < 4 + static_cast<std::size_t>(count_bytes) || count_bytes % size != 0) {
    fail(path, "DataArray shorter than its byte count");
  }
  const unsigned char* data = bytes.data() + 4;
  const std::size_t n = count_bytes / size;
  if (array.type == "Float64") convert<double>(data, n, array.values);
  if (array.type == "Float32") convert<float>(data, n, array.values);
  if (array.type == "UInt32") convert<std::uint32_t>(data, n, array.values);
  if (array.type == "Int32") convert<std::int32_t>(data, n, array.values);
  if (array.type == "UInt16") convert<std::uint16_t>(data, n, array.values);
  if (array.type == "UInt8") convert<std::uint8_t>(data, n, array.values);
  return array;
}

}  // namespace

VtuSnapshot read_vtu_file(const std::filesystem::path& path,
                          const std::vector<std::string>& fields) {
  const std::string text = read_file(path);
  const std::string_view doc(text);
  if (doc.find("<VTKFile") == std::string_view::npos ||
      attribute(doc.substr(doc.find("<VTKFile"), 200), "byte_order") != "LittleEndian") {
    fail(path, "not a little-endian VTK XML file");
  }
  VtuSnapshot snapshot;
  const std::size_t piece = doc.find("<Piece");
  if (piece == std::string_view::npos) fail(path, "no <Piece>");
  const std::string_view piece_tag = doc.substr(piece, doc.find('>', piece) - piece);
  const std::string_view n_points = attribute(piece_tag, "NumberOfPoints");
  if (n_points.empty()) fail(path, "no NumberOfPoints");
  snapshot.points = std::stoul(std::string(n_points));

  bool have_points = false;
  std::size_t at = 0;
  while ((at = doc.find("<DataArray", at)) != std::string_view::npos) {
    const std::size_t tag_end = doc.find('>', at);
    const std::size_t close = doc.find("</DataArray>", tag_end);
    if (tag_end == std::string_view::npos || close == std::string_view::npos) {
      fail(path, "unterminated DataArray");
    }
    const std::string_view tag = doc.substr(at, tag_end - at);
    const std::string_view body = doc.substr(tag_end + 1, close - tag_end - 1);
    const std::string name(attribute(tag, "Name"));
    at = close;
    if (name == "TimeValue") {
      const VtuArray t = decode_array(tag, body, path);
      if (!t.values.empty()) snapshot.time_s = t.values.front();
    } else if (name == "Points") {
      const VtuArray p = decode_array(tag, body, path);
      if (p.components != 3 || p.values.size() != 3 * snapshot.points) {
        fail(path, "Points do not hold 3 components per point");
      }
      snapshot.x_m.resize(snapshot.points);
      snapshot.y_m.resize(snapshot.points);
      snapshot.z_m.resize(snapshot.points);
      for (std::size_t i = 0; i < snapshot.points; ++i) {
        snapshot.x_m[i] = p.values[3 * i];
        snapshot.y_m[i] = p.values[3 * i + 1];
        snapshot.z_m[i] = p.values[3 * i + 2];
      }
      have_points = true;
    } else if (std::find(fields.begin(), fields.end(), name) != fields.end()) {
      VtuArray a = decode_array(tag, body, path);
      if (a.values.size() != a.components * snapshot.points) {
        fail(path, fmt::format("DataArray '{}' does not hold one value per point", name));
      }
      snapshot.point_data.emplace(name, std::move(a));
    }
  }
  if (!have_points) fail(path, "no Points");
  for (const std::string& f : fields) {
    if (!snapshot.point_data.count(f)) fail(path, fmt::format("no point field '{}'", f));
  }
  return snapshot;
}

std::vector<PvdFileEntry> read_pvd_file(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  const std::string_view doc(text);
  std::vector<PvdFileEntry> entries;
  std::size_t at = 0;
  while ((at = doc.find("<DataSet", at)) != std::string_view::npos) {
    const std::size_t end = doc.find('>', at);
    if (end == std::string_view::npos) fail(path, "unterminated DataSet");
    const std::string_view tag = doc.substr(at, end - at);
    const std::string_view t = attribute(tag, "timestep");
    const std::string_view f = attribute(tag, "file");
    if (t.empty() || f.empty()) fail(path, "DataSet without timestep or file");
    const std::string_view part = attribute(tag, "part");
    int part_number = 0;
    if (!part.empty()) {
      const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), part_number);
      if (ec != std::errc() || end != part.data() + part.size() || part_number < 0) {
        fail(path, fmt::format("DataSet part '{}' is not a whole number", part));
      }
    }
    entries.push_back(
        {std::stod(std::string(t)), path.parent_path() / std::string(f), part_number});
    at = end;
  }
  return entries;
}

}  // namespace pierflow::report
