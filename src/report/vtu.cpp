#include "pierflow/report/vtu.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>
#include <type_traits>

#include <fmt/format.h>

#include "pierflow/report/atomic_file.hpp"

namespace pierflow::report {
namespace {

constexpr std::uint8_t kVtkVertex = 1;  // VTK cell type VTK_VERTEX

// Streaming base64 (RFC 4648, with padding) into an ostream.
class Base64Writer {
 public:
  explicit Base64Writer(std::ostream& out) : out_(out) {}

  void write(const unsigned char* data, std::size_t size) {
    while (size > 0 && pending_size_ > 0) {
      pending_[pending_size_++] = *data++;
      --size;
      if (pending_size_ == 3) {
        encode(pending_.data(), 3);
        pending_size_ = 0;
      }
    }
    if (pending_size_ > 0) return;  // all of it went to the carry, which is not full yet
    for (; size >= 3; size -= 3, data += 3) encode(data, 3);
    std::copy(data, data + size, pending_.begin());
    pending_size_ = size;
  }

  void finish() {
    if (pending_size_ > 0) encode(pending_.data(), pending_size_);
    pending_size_ = 0;
    out_.write(chars_.data(), static_cast<std::streamsize>(chars_size_));
    chars_size_ = 0;
  }

 private:
  // Encodes 1 to 3 bytes as four characters.
  void encode(const unsigned char* in, std::size_t n) {
    static constexpr std::string_view kAlphabet =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    if (chars_size_ + 4 > chars_.size()) {
      out_.write(chars_.data(), static_cast<std::streamsize>(chars_size_));
      chars_size_ = 0;
    }
    const std::uint32_t triple = (std::uint32_t{in[0]} << 16) |
                                 (n > 1 ? std::uint32_t{in[1]} << 8 : 0U) |
                                 (n > 2 ? std::uint32_t{in[2]} : 0U);
    char* c = chars_.data() + chars_size_;
    c[0] = kAlphabet[(triple >> 18) & 0x3f];
    c[1] = kAlphabet[(triple >> 12) & 0x3f];
    c[2] = n > 1 ? kAlphabet[(triple >> 6) & 0x3f] : '=';
    c[3] = n > 2 ? kAlphabet[triple & 0x3f] : '=';
    chars_size_ += 4;
  }

  std::ostream& out_;
  std::array<unsigned char, 3> pending_{};
  std::size_t pending_size_ = 0;
  std::array<char, 4096> chars_{};
  std::size_t chars_size_ = 0;
};

template <typename T>
constexpr std::string_view vtk_type_name() {
  if constexpr (std::is_same_v<T, float>) {
    return "Float32";
  } else if constexpr (std::is_same_v<T, double>) {
    return "Float64";
  } else if constexpr (std::is_same_v<T, std::uint8_t>) {
    return "UInt8";
  } else if constexpr (std::is_same_v<T, std::uint16_t>) {
    return "UInt16";
  } else if constexpr (std::is_same_v<T, std::uint32_t>) {
    return "UInt32";
  } else {
    static_assert(std::is_same_v<T, std::int32_t>, "no VTK type name for this type");
    return "Int32";
  }
}

// Little-endian bytes of `value`, whatever the byte order of this machine.
template <typename T>
void store_little_endian(unsigned char* out, T value) {
  using Bits = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const auto bits = std::bit_cast<Bits>(value);
  for (std::size_t b = 0; b < sizeof(T); ++b) {
    out[b] = static_cast<unsigned char>((bits >> (8 * b)) & 0xffU);
  }
}

std::string xml_escape(std::string_view text) {
  std::string escaped;
  escaped.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        escaped += "&amp;";
        break;
      case '<':
        escaped += "&lt;";
        break;
      case '>':
        escaped += "&gt;";
        break;
      case '"':
        escaped += "&quot;";
        break;
      case '\'':
        escaped += "&apos;";
        break;
      default:
        escaped += c;
    }
  }
  return escaped;
}

std::string_view type_name(VtuValueType type) {
  switch (type) {
    case VtuValueType::float32:
      return "Float32";
    case VtuValueType::float64:
      return "Float64";
    case VtuValueType::uint8:
      return "UInt8";
    case VtuValueType::uint16:
      return "UInt16";
    case VtuValueType::uint32:
      return "UInt32";
    case VtuValueType::int32:
      break;
  }
  return "Int32";
}

std::size_t type_size(VtuValueType type) {
  switch (type) {
    case VtuValueType::float64:
      return 8;
    case VtuValueType::uint8:
      return 1;
    case VtuValueType::uint16:
      return 2;
    default:
      return 4;
  }
}

// The text of a DataArray element around its base64 data, and the data's length: one function
// for the writer and for vtu_file_bytes(), so that the size is the size written.
std::string array_head(std::string_view indent, std::string_view type,
                       std::string_view attributes) {
  return fmt::format("{}<DataArray type=\"{}\"{} format=\"binary\">\n{}  ", indent, type,
                     attributes, indent);
}
std::string array_tail(std::string_view indent) {
  return fmt::format("\n{}</DataArray>\n", indent);
}
std::uintmax_t base64_chars(std::uintmax_t bytes) {
  return 4 * ((bytes + 2) / 3);
}

// One DataArray element: `count` values of type T, value k given by get(k), in binary format.
// `attributes` holds Name / NumberOfComponents / NumberOfTuples as needed.
template <typename T, typename Get>
void write_data_array(std::ostream& out, std::string_view indent, std::string_view attributes,
                      std::size_t count, Get get) {
  if (count > std::numeric_limits<std::uint32_t>::max() / sizeof(T)) {
    throw std::invalid_argument(
        fmt::format("VTU data array{} of {} values exceeds the 4 GiB limit of a UInt32 header",
                    attributes, count));
  }
  const std::size_t bytes = count * sizeof(T);
  out << array_head(indent, vtk_type_name<T>(), attributes);
  Base64Writer base64(out);
  std::array<unsigned char, 4> header{};
  store_little_endian(header.data(), static_cast<std::uint32_t>(bytes));
  base64.write(header.data(), header.size());
  constexpr std::size_t kBlockValues = 4096;
  std::array<unsigned char, kBlockValues * sizeof(T)> block{};
  for (std::size_t first = 0; first < count; first += kBlockValues) {
    const std::size_t n = std::min(kBlockValues, count - first);
    for (std::size_t k = 0; k < n; ++k) {
      store_little_endian(block.data() + k * sizeof(T), static_cast<T>(get(first + k)));
    }
    base64.write(block.data(), n * sizeof(T));
  }
  base64.finish();
  out << array_tail(indent);
}

// Interleaved 3-vector of the points `at(0) .. at(n - 1)` from three component arrays, as T.
template <typename T, typename At>
void write_vector_array(std::ostream& out, std::string_view indent, std::string_view attributes,
                        std::size_t n, At at, std::span<const double> x, std::span<const double> y,
                        std::span<const double> z) {
  write_data_array<T>(out, indent, attributes, 3 * n, [&](std::size_t k) {
    const std::size_t i = at(k / 3);
    switch (k % 3) {
      case 0:
        return x[i];
      case 1:
        return y[i];
      default:
        return z[i];
    }
  });
}

std::string name_attribute(std::string_view name) {
  return fmt::format(" Name=\"{}\"", xml_escape(name));
}
std::string vector_attributes(std::string_view name) {
  return name_attribute(name) + " NumberOfComponents=\"3\"";
}

void check_points(const VtuPoints& points) {
  const std::size_t n = points.x_m.size();  // elements of the input arrays
  if (points.y_m.size() != n || points.z_m.size() != n) {
    throw std::invalid_argument(
        fmt::format("VTU positions: {} x, {} y, {} z", n, points.y_m.size(), points.z_m.size()));
  }
  if (points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max())) {
    throw std::invalid_argument(
        fmt::format("VTU: {} points exceed the Int32 cell index", points.size()));
  }
  for (const std::uint32_t i : points.selection) {
    if (i >= n) {
      throw std::invalid_argument(
          fmt::format("VTU selection: index {} of arrays of {} values", i, n));
    }
  }
  std::vector<std::string_view> names;
  const auto check = [&](std::string_view name, std::size_t size) {
    if (name.empty()) throw std::invalid_argument("VTU point field without a name");
    if (std::find(names.begin(), names.end(), name) != names.end()) {
      throw std::invalid_argument(fmt::format("VTU point field '{}' appears twice", name));
    }
    names.push_back(name);
    if (size != n) {
      throw std::invalid_argument(
          fmt::format("VTU point field '{}' has {} values for {} points", name, size, n));
    }
  };
  for (const VtuScalarField& f : points.scalars) check(f.name, f.values.size());
  for (const VtuVectorField& f : points.vectors) {
    check(f.name, f.x.size());
    if (f.y.size() != n || f.z.size() != n) {
      throw std::invalid_argument(fmt::format("VTU vector field '{}': {} x, {} y, {} z", f.name,
                                              f.x.size(), f.y.size(), f.z.size()));
    }
  }
  for (const VtuIntegerField& f : points.integers) {
    check(f.name, std::visit([](auto values) { return values.size(); }, f.values));
  }
}

// The document's fixed text, shared by the writer and vtu_file_bytes().
constexpr std::string_view kPreamble =
    "<?xml version=\"1.0\"?>\n"
    "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
    "header_type=\"UInt32\">\n"
    "  <UnstructuredGrid>\n";
constexpr std::string_view kFieldDataOpen = "    <FieldData>\n";
constexpr std::string_view kFieldDataClose = "    </FieldData>\n";
constexpr std::string_view kTimeIndent = "      ";
constexpr std::string_view kTimeAttributes = " Name=\"TimeValue\" NumberOfTuples=\"1\"";
constexpr std::string_view kField = "        ";
constexpr std::string_view kPointDataOpen = "      <PointData>\n";
constexpr std::string_view kPointDataClose = "      </PointData>\n";
constexpr std::string_view kPointsOpen = "      <Points>\n";
constexpr std::string_view kPointsClose = "      </Points>\n";
constexpr std::string_view kPointsAttributes = " Name=\"Points\" NumberOfComponents=\"3\"";
constexpr std::string_view kCellsOpen = "      <Cells>\n";
constexpr std::string_view kConnectivity = " Name=\"connectivity\"";
constexpr std::string_view kOffsets = " Name=\"offsets\"";
constexpr std::string_view kTypes = " Name=\"types\"";
constexpr std::string_view kClosing =
    "      </Cells>\n"
    "    </Piece>\n"
    "  </UnstructuredGrid>\n"
    "</VTKFile>\n";

std::string piece_open(std::size_t n) {
  return fmt::format("    <Piece NumberOfPoints=\"{}\" NumberOfCells=\"{}\">\n", n, n);
}

}  // namespace

void write_vtu(std::ostream& out, const VtuPoints& points) {
  check_points(points);
  const std::size_t n = points.size();
  const std::span<const std::uint32_t> selection = points.selection;
  const auto at = [selection](std::size_t k) -> std::size_t {
    return selection.empty() ? k : selection[k];
  };
  out << kPreamble;
  if (points.time_s) {
    out << kFieldDataOpen;
    write_data_array<double>(out, kTimeIndent, kTimeAttributes, 1,
                             [&](std::size_t) { return *points.time_s; });
    out << kFieldDataClose;
  }
  out << piece_open(n);

  out << kPointDataOpen;
  for (const VtuScalarField& f : points.scalars) {
    const auto get = [&f, &at](std::size_t k) { return f.values[at(k)]; };
    if (f.precision == FloatPrecision::float32) {
      write_data_array<float>(out, kField, name_attribute(f.name), n, get);
    } else {
      write_data_array<double>(out, kField, name_attribute(f.name), n, get);
    }
  }
  for (const VtuVectorField& f : points.vectors) {
    const std::string attributes = vector_attributes(f.name);
    if (f.precision == FloatPrecision::float32) {
      write_vector_array<float>(out, kField, attributes, n, at, f.x, f.y, f.z);
    } else {
      write_vector_array<double>(out, kField, attributes, n, at, f.x, f.y, f.z);
    }
  }
  for (const VtuIntegerField& f : points.integers) {
    std::visit(
        [&](auto values) {
          using T = typename decltype(values)::value_type;
          write_data_array<T>(out, kField, name_attribute(f.name), n,
                              [values, &at](std::size_t k) { return values[at(k)]; });
        },
        f.values);
  }
  out << kPointDataClose;

  out << kPointsOpen;
  if (points.position_precision == FloatPrecision::float32) {
    write_vector_array<float>(out, kField, kPointsAttributes, n, at, points.x_m, points.y_m,
                              points.z_m);
  } else {
    write_vector_array<double>(out, kField, kPointsAttributes, n, at, points.x_m, points.y_m,
                               points.z_m);
  }
  out << kPointsClose;

  // One vertex cell per point: cell i is point i.
  out << kCellsOpen;
  write_data_array<std::int32_t>(out, kField, kConnectivity, n, [](std::size_t i) { return i; });
  write_data_array<std::int32_t>(out, kField, kOffsets, n, [](std::size_t i) { return i + 1; });
  write_data_array<std::uint8_t>(out, kField, kTypes, n, [](std::size_t) { return kVtkVertex; });
  out << kClosing;
}

VtuLayout layout_of(const VtuPoints& points) {
  VtuLayout layout;
  layout.points = points.size();
  layout.position_precision = points.position_precision;
  layout.time = points.time_s.has_value();
  const auto floating = [](FloatPrecision p) {
    return p == FloatPrecision::float32 ? VtuValueType::float32 : VtuValueType::float64;
  };
  for (const VtuScalarField& f : points.scalars) {
    layout.fields.push_back({f.name, floating(f.precision), 1});
  }
  for (const VtuVectorField& f : points.vectors) {
    layout.fields.push_back({f.name, floating(f.precision), 3});
  }
  for (const VtuIntegerField& f : points.integers) {
    const VtuValueType type = std::visit(
        [](auto values) {
          using T = typename decltype(values)::value_type;
          if constexpr (std::is_same_v<T, std::uint8_t>) return VtuValueType::uint8;
          if constexpr (std::is_same_v<T, std::uint16_t>) return VtuValueType::uint16;
          if constexpr (std::is_same_v<T, std::uint32_t>) return VtuValueType::uint32;
          return VtuValueType::int32;
        },
        f.values);
    layout.fields.push_back({f.name, type, 1});
  }
  return layout;
}

std::uintmax_t vtu_file_bytes(const VtuLayout& layout) {
  const std::uintmax_t n = layout.points;
  const auto array_bytes = [](std::string_view indent, VtuValueType type,
                              std::string_view attributes, std::uintmax_t count) {
    return array_head(indent, type_name(type), attributes).size() +
           base64_chars(4 + count * type_size(type)) + array_tail(indent).size();
  };
  std::uintmax_t bytes = kPreamble.size() + piece_open(layout.points).size();
  if (layout.time) {
    bytes += kFieldDataOpen.size() + kFieldDataClose.size() +
             array_bytes(kTimeIndent, VtuValueType::float64, kTimeAttributes, 1);
  }
  bytes += kPointDataOpen.size() + kPointDataClose.size();
  for (const VtuFieldLayout& f : layout.fields) {
    const std::string attributes =
        f.components == 3 ? vector_attributes(f.name) : name_attribute(f.name);
    bytes += array_bytes(kField, f.type, attributes, f.components * n);
  }
  const VtuValueType position = layout.position_precision == FloatPrecision::float32
                                    ? VtuValueType::float32
                                    : VtuValueType::float64;
  bytes += kPointsOpen.size() + kPointsClose.size() +
           array_bytes(kField, position, kPointsAttributes, 3 * n);
  bytes += kCellsOpen.size() + array_bytes(kField, VtuValueType::int32, kConnectivity, n) +
           array_bytes(kField, VtuValueType::int32, kOffsets, n) +
           array_bytes(kField, VtuValueType::uint8, kTypes, n) + kClosing.size();
  return bytes;
}

void write_vtu_file(const std::filesystem::path& path, const VtuPoints& points) {
  check_points(points);
  AtomicFile file(path);
  write_vtu(file.stream(), points);
  file.commit();
}

PvdIndex::PvdIndex(std::filesystem::path pvd_path, std::vector<std::filesystem::path> static_parts)
    : PvdIndex(std::move(pvd_path), {}, std::move(static_parts)) {}

PvdIndex::PvdIndex(std::filesystem::path pvd_path, std::vector<PvdEntry> entries,
                   std::vector<std::filesystem::path> static_parts)
    : path_(std::move(pvd_path)), static_parts_(std::move(static_parts)) {
  for (const std::filesystem::path& file : static_parts_) {
    if (file.empty() || file.is_absolute()) {
      throw std::invalid_argument(
          fmt::format("{}: part '{}' must be relative to the index's directory", path_.string(),
                      file.string()));
    }
  }
  for (PvdEntry& entry : entries) {
    check_entry(entry.time_s, entry.file);
    entries_.push_back(std::move(entry));
  }
  write();
}

void PvdIndex::check_entry(double time_s, const std::filesystem::path& file) const {
  if (!std::isfinite(time_s)) {
    throw std::invalid_argument(fmt::format("{}: snapshot time {} s", path_.string(), time_s));
  }
  if (!entries_.empty() && !(time_s > entries_.back().time_s)) {
    throw std::invalid_argument(fmt::format("{}: snapshot time {} s does not follow {} s",
                                            path_.string(), time_s, entries_.back().time_s));
  }
  if (file.empty() || file.is_absolute()) {
    throw std::invalid_argument(
        fmt::format("{}: snapshot '{}' must be relative to the index's directory", path_.string(),
                    file.string()));
  }
}

void PvdIndex::add(double time_s, const std::filesystem::path& file) {
  check_entry(time_s, file);
  entries_.push_back({time_s, file});
  try {
    write();
  } catch (...) {
    entries_.pop_back();  // keep entries() equal to what the index on disk lists
    throw;
  }
}

void PvdIndex::add_snapshot(double time_s, const std::filesystem::path& file, VtuPoints points) {
  check_entry(time_s, file);
  const std::filesystem::path target = path_.parent_path() / file;
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  points.time_s = time_s;
  write_vtu_file(target, points);
  add(time_s, file);
}

void PvdIndex::write() const {
  fmt::memory_buffer out;
  const auto text = fmt::appender(out);
  fmt::format_to(text,
                 "<?xml version=\"1.0\"?>\n"
                 "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                 "  <Collection>\n");
  for (const PvdEntry& entry : entries_) {
    fmt::format_to(text, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   entry.time_s, xml_escape(entry.file.generic_string()));
    for (std::size_t k = 0; k < static_parts_.size(); ++k) {
      fmt::format_to(text, "    <DataSet timestep=\"{}\" group=\"\" part=\"{}\" file=\"{}\"/>\n",
                     entry.time_s, k + 1, xml_escape(static_parts_[k].generic_string()));
    }
  }
  fmt::format_to(text,
                 "  </Collection>\n"
                 "</VTKFile>\n");
  write_file_atomic(path_, std::string_view(out.data(), out.size()));
}

}  // namespace pierflow::report
