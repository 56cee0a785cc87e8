// VTU snapshots and the PVD index, checked by parsing the XML and decoding the base64 data here,
// independently of the writer.
#include "pierflow/report/vtu.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/report/atomic_file.hpp"
#include "report_scratch_dir.hpp"

namespace pierflow::report {
namespace {

using test::ScratchDir;

// --- a minimal XML reader: elements, attributes, text; throws on malformed structure --------

struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::vector<Element> children;

  const std::string& attribute(const std::string& key) const {
    const auto it = attributes.find(key);
    if (it == attributes.end()) throw std::runtime_error("<" + name + "> has no " + key);
    return it->second;
  }
  // Every descendant element called `tag`, in document order.
  std::vector<const Element*> find_all(std::string_view tag) const {
    std::vector<const Element*> found;
    for (const Element& child : children) {
      if (child.name == tag) found.push_back(&child);
      const auto deeper = child.find_all(tag);
      found.insert(found.end(), deeper.begin(), deeper.end());
    }
    return found;
  }
  const Element& only(std::string_view tag) const {
    const auto found = find_all(tag);
    if (found.size() != 1) throw std::runtime_error("expected one <" + std::string(tag) + ">");
    return *found.front();
  }
};

class XmlReader {
 public:
  explicit XmlReader(std::string_view text) : s_(text) {}

  Element document() {
    skip_blanks();
    if (s_.substr(pos_, 5) != "<?xml") fail("no XML declaration");
    pos_ = s_.find("?>", pos_);
    if (pos_ == std::string_view::npos) fail("unterminated XML declaration");
    pos_ += 2;
    skip_blanks();
    Element root = element();
    skip_blanks();
    if (pos_ != s_.size()) fail("content after the root element");
    return root;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error("XML at byte " + std::to_string(pos_) + ": " + what);
  }
  char peek() const {
    if (pos_ >= s_.size()) fail("unexpected end");
    return s_[pos_];
  }
  void expect(char c) {
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  void skip_blanks() {
    while (pos_ < s_.size() && std::string_view(" \t\r\n").find(s_[pos_]) != std::string::npos) {
      ++pos_;
    }
  }
  std::string name() {
    const std::size_t start = pos_;
    while (pos_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[pos_])) ||
                                s_[pos_] == '_' || s_[pos_] == '-' || s_[pos_] == ':')) {
      ++pos_;
    }
    if (pos_ == start) fail("expected a name");
    return std::string(s_.substr(start, pos_ - start));
  }
  static std::string unescape(std::string_view v) {
    static const std::map<std::string, char, std::less<>> entities = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    std::string out;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (v[i] != '&') {
        out += v[i];
        continue;
      }
      const std::size_t semi = v.find(';', i);
      const auto it = entities.find(v.substr(i + 1, semi - i - 1));
      if (semi == std::string_view::npos || it == entities.end()) {
        throw std::runtime_error("bad entity");
      }
      out += it->second;
      i = semi;
    }
    return out;
  }
  Element element() {
    expect('<');
    Element e;
    e.name = name();
    for (;;) {
      skip_blanks();
      if (peek() == '/') {
        ++pos_;
        expect('>');
        return e;
      }
      if (peek() == '>') {
        ++pos_;
        break;
      }
      const std::string key = name();
      skip_blanks();
      expect('=');
      skip_blanks();
      const char quote = peek();
      if (quote != '"' && quote != '\'') fail("unquoted attribute");
      ++pos_;
      const std::size_t end = s_.find(quote, pos_);
      if (end == std::string_view::npos) fail("unterminated attribute");
      const std::string_view raw = s_.substr(pos_, end - pos_);
      if (raw.find('<') != std::string_view::npos) fail("'<' in attribute");
      if (!e.attributes.emplace(key, unescape(raw)).second) fail("duplicate attribute " + key);
      pos_ = end + 1;
    }
    for (;;) {
      if (s_.substr(pos_, 2) == "</") {
        pos_ += 2;
        if (name() != e.name) fail("closing tag does not match <" + e.name + ">");
        skip_blanks();
        expect('>');
        return e;
      }
      if (peek() == '<') {
        e.children.push_back(element());
      } else {
        const std::size_t end = s_.find('<', pos_);
        if (end == std::string_view::npos) fail("unterminated <" + e.name + ">");
        e.text += unescape(s_.substr(pos_, end - pos_));
        pos_ = end;
      }
    }
  }

  std::string_view s_;
  std::size_t pos_ = 0;
};

// --- base64 and the binary DataArray layout ---------------------------------------------------

std::vector<std::uint8_t> decode_base64(std::string_view text) {
  const std::string_view alphabet =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string chars;
  for (const char c : text) {
    if (c != ' ' && c != '\n' && c != '\r' && c != '\t') chars += c;
  }
  if (chars.size() % 4 != 0) throw std::runtime_error("base64 length not a multiple of 4");
  std::vector<std::uint8_t> bytes;
  for (std::size_t g = 0; g < chars.size(); g += 4) {
    std::uint32_t bits = 0;
    int padding = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      const char c = chars[g + k];
      bits <<= 6;
      if (c == '=') {
        ++padding;
      } else {
        if (padding > 0) throw std::runtime_error("base64 data after padding");
        const std::size_t v = alphabet.find(c);
        if (v == std::string_view::npos) throw std::runtime_error("not a base64 character");
        bits |= static_cast<std::uint32_t>(v);
      }
    }
    if (padding > 2 || (padding > 0 && g + 4 != chars.size())) {
      throw std::runtime_error("base64 padding inside the stream");
    }
    bytes.push_back(static_cast<std::uint8_t>(bits >> 16));
    if (padding < 2) bytes.push_back(static_cast<std::uint8_t>(bits >> 8));
    if (padding < 1) bytes.push_back(static_cast<std::uint8_t>(bits));
  }
  return bytes;
}

template <typename T>
T little_endian_at(const std::vector<std::uint8_t>& bytes, std::size_t offset) {
  std::uint64_t bits = 0;
  for (std::size_t b = 0; b < sizeof(T); ++b) {
    bits |= std::uint64_t{bytes.at(offset + b)} << (8 * b);
  }
  if constexpr (sizeof(T) == 8) {
    return std::bit_cast<T>(bits);
  } else if constexpr (sizeof(T) == 4) {
    return std::bit_cast<T>(static_cast<std::uint32_t>(bits));
  } else if constexpr (sizeof(T) == 2) {
    return std::bit_cast<T>(static_cast<std::uint16_t>(bits));
  } else {
    return std::bit_cast<T>(static_cast<std::uint8_t>(bits));
  }
}

// Decodes a format="binary" DataArray: checks the UInt32 byte-count header against the data,
// the type name and the component count, and returns the values.
template <typename T>
std::vector<T> values_of(const Element& array, std::string_view type, std::size_t components) {
  EXPECT_EQ(array.attribute("format"), "binary");
  EXPECT_EQ(array.attribute("type"), type);
  const auto it = array.attributes.find("NumberOfComponents");
  EXPECT_EQ(it == array.attributes.end() ? std::size_t{1} : std::stoul(it->second), components);
  const std::vector<std::uint8_t> bytes = decode_base64(array.text);
  EXPECT_GE(bytes.size(), 4U);
  const auto header = little_endian_at<std::uint32_t>(bytes, 0);
  EXPECT_EQ(header, bytes.size() - 4) << "byte-count header of " << array.attributes.at("Name");
  EXPECT_EQ((bytes.size() - 4) % (sizeof(T) * components), 0U);
  std::vector<T> values;
  for (std::size_t offset = 4; offset + sizeof(T) <= bytes.size(); offset += sizeof(T)) {
    values.push_back(little_endian_at<T>(bytes, offset));
  }
  return values;
}

const Element& array_named(const Element& root, std::string_view name) {
  for (const Element* array : root.find_all("DataArray")) {
    if (array->attributes.count("Name") && array->attributes.at("Name") == name) return *array;
  }
  throw std::runtime_error("no DataArray " + std::string(name));
}

Element parse_vtu(const VtuPoints& points) {
  std::ostringstream out;
  write_vtu(out, points);
  return XmlReader(out.str()).document();
}

// --- tests ------------------------------------------------------------------------------------

struct Snapshot {
  std::vector<double> x = {0.0, 1.5, -2.25};
  std::vector<double> y = {0.1, 0.2, 0.3};
  std::vector<double> z = {1e-3, 2.0, 3.0};
  std::vector<double> rho = {1800.0, 1800.5, 1799.25};
  std::vector<double> p = {101325.0, 1.0 / 3.0, -5.0};
  std::vector<double> vx = {1.0, 2.0, 3.0};
  std::vector<double> vy = {-1.0, -2.0, -3.0};
  std::vector<double> vz = {0.1, 0.2, 0.3};
  std::vector<std::uint8_t> kind = {0, 1, 1};
  std::vector<std::uint16_t> group = {0, 2, 65535};
  std::vector<std::uint32_t> id = {7, 4000000000U, 0};
  std::vector<std::int32_t> signed_tag = {-1, 0, 2147483647};

  VtuPoints points() const {
    VtuPoints pts;
    pts.x_m = x;
    pts.y_m = y;
    pts.z_m = z;
    pts.scalars = {{"rho_kg_m3", rho, FloatPrecision::float32},
                   {"p_Pa", p, FloatPrecision::float64}};
    pts.vectors = {{"v_m_s", vx, vy, vz, FloatPrecision::float32}};
    pts.integers = {{"kind", std::span<const std::uint8_t>(kind)},
                    {"group", std::span<const std::uint16_t>(group)},
                    {"id", std::span<const std::uint32_t>(id)},
                    {"tag", std::span<const std::int32_t>(signed_tag)}};
    pts.time_s = 0.25;
    return pts;
  }
};

TEST(ReportVtu, DocumentStructure) {
  const Snapshot s;
  const Element root = parse_vtu(s.points());
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attribute("type"), "UnstructuredGrid");
  EXPECT_EQ(root.attribute("version"), "1.0");
  EXPECT_EQ(root.attribute("byte_order"), "LittleEndian");
  EXPECT_EQ(root.attribute("header_type"), "UInt32");
  ASSERT_EQ(root.children.size(), 1U);
  const Element& grid = root.children.front();
  EXPECT_EQ(grid.name, "UnstructuredGrid");
  const Element& piece = grid.only("Piece");
  EXPECT_EQ(piece.attribute("NumberOfPoints"), "3");
  EXPECT_EQ(piece.attribute("NumberOfCells"), "3");
  EXPECT_EQ(piece.only("PointData").find_all("DataArray").size(), 7U);
  EXPECT_EQ(piece.only("Points").find_all("DataArray").size(), 1U);
  EXPECT_EQ(piece.only("Cells").find_all("DataArray").size(), 3U);
  EXPECT_EQ(grid.only("FieldData").only("DataArray").attribute("Name"), "TimeValue");
}

TEST(ReportVtu, BinaryArraysDecodeToTheInput) {
  const Snapshot s;
  const Element root = parse_vtu(s.points());

  const auto positions = values_of<double>(root.only("Points").only("DataArray"), "Float64", 3);
  ASSERT_EQ(positions.size(), 9U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(positions[3 * i], s.x[i]);
    EXPECT_EQ(positions[3 * i + 1], s.y[i]);
    EXPECT_EQ(positions[3 * i + 2], s.z[i]);
  }
  const auto rho = values_of<float>(array_named(root, "rho_kg_m3"), "Float32", 1);
  const auto p = values_of<double>(array_named(root, "p_Pa"), "Float64", 1);
  const auto v = values_of<float>(array_named(root, "v_m_s"), "Float32", 3);
  ASSERT_EQ(rho.size(), 3U);
  ASSERT_EQ(p.size(), 3U);
  ASSERT_EQ(v.size(), 9U);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(rho[i], static_cast<float>(s.rho[i]));
    EXPECT_EQ(p[i], s.p[i]);
    EXPECT_EQ(v[3 * i], static_cast<float>(s.vx[i]));
    EXPECT_EQ(v[3 * i + 1], static_cast<float>(s.vy[i]));
    EXPECT_EQ(v[3 * i + 2], static_cast<float>(s.vz[i]));
  }
  EXPECT_EQ(values_of<std::uint8_t>(array_named(root, "kind"), "UInt8", 1), s.kind);
  EXPECT_EQ(values_of<std::uint16_t>(array_named(root, "group"), "UInt16", 1), s.group);
  EXPECT_EQ(values_of<std::uint32_t>(array_named(root, "id"), "UInt32", 1), s.id);
  EXPECT_EQ(values_of<std::int32_t>(array_named(root, "tag"), "Int32", 1), s.signed_tag);

  EXPECT_EQ(values_of<std::int32_t>(array_named(root, "connectivity"), "Int32", 1),
            (std::vector<std::int32_t>{0, 1, 2}));
  EXPECT_EQ(values_of<std::int32_t>(array_named(root, "offsets"), "Int32", 1),
            (std::vector<std::int32_t>{1, 2, 3}));
  EXPECT_EQ(values_of<std::uint8_t>(array_named(root, "types"), "UInt8", 1),
            (std::vector<std::uint8_t>{1, 1, 1}));  // VTK_VERTEX
  const Element& time = array_named(root, "TimeValue");
  EXPECT_EQ(time.attribute("NumberOfTuples"), "1");
  EXPECT_EQ(values_of<double>(time, "Float64", 1), std::vector<double>{0.25});
}

TEST(ReportVtu, HeaderAndDataAreOneBase64Stream) {
  const Snapshot s;
  const Element root = parse_vtu(s.points());
  // 4 header bytes + 3 UInt8 = 7 bytes: one stream of 12 characters, padded only at its end.
  // Encoded separately, the header alone would give "AwAAAA==" with padding mid-stream.
  std::string text = array_named(root, "kind").text;
  std::erase_if(text, [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
  // Header 3 (03 00 00 00) followed by the kinds 00 01 01.
  EXPECT_EQ(text, "AwAAAAABAQ==");
}

namespace {

// Every array of n points, written in 4096-value blocks after a 4-byte header, decodes to its
// input; the UInt8 arrays leave the base64 encoder a carry of 1 byte before the blocks whose
// index is a multiple of 3 (n = 1 and n = 1 (mod 12288) end on such a block).
void expect_snapshot_of_n_points_decodes(std::size_t n) {
  SCOPED_TRACE("n = " + std::to_string(n));
  std::vector<double> x(n), y(n), z(n), h(n);
  std::vector<std::uint8_t> kind(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = 0.001 * static_cast<double>(i);
    y[i] = -x[i];
    z[i] = std::sin(x[i]);
    h[i] = 1.0 + 1e-9 * static_cast<double>(i);
    kind[i] = static_cast<std::uint8_t>(i % 3);
  }
  VtuPoints pts;
  pts.x_m = x;
  pts.y_m = y;
  pts.z_m = z;
  pts.scalars = {{"h_m", h, FloatPrecision::float64}};
  pts.integers = {{"kind", std::span<const std::uint8_t>(kind)}};
  const Element root = parse_vtu(pts);
  EXPECT_EQ(root.only("Piece").attribute("NumberOfPoints"), std::to_string(n));
  EXPECT_EQ(values_of<double>(array_named(root, "h_m"), "Float64", 1), h);
  EXPECT_EQ(values_of<std::uint8_t>(array_named(root, "kind"), "UInt8", 1), kind);
  const auto positions = values_of<double>(root.only("Points").only("DataArray"), "Float64", 3);
  ASSERT_EQ(positions.size(), 3 * n);
  EXPECT_EQ(positions[3 * (n - 1) + 2], z[n - 1]);
  const auto offsets = values_of<std::int32_t>(array_named(root, "offsets"), "Int32", 1);
  EXPECT_EQ(offsets.back(), static_cast<std::int32_t>(n));
  EXPECT_EQ(values_of<std::uint8_t>(array_named(root, "types"), "UInt8", 1),
            std::vector<std::uint8_t>(n, 1));       // VTK_VERTEX
  EXPECT_TRUE(root.find_all("FieldData").empty());  // no time given
}

}  // namespace

TEST(ReportVtu, SnapshotsOfEveryBlockPatternDecode) {
  // one point; several blocks with an odd tail; counts whose last block takes a 1-byte carry
  for (const std::size_t n : {1, 2, 3, 10007, 12289, 12290, 24577})
    expect_snapshot_of_n_points_decodes(n);
}

TEST(ReportVtu, EmptySnapshotIsValid) {
  VtuPoints pts;
  pts.position_precision = FloatPrecision::float32;
  const Element root = parse_vtu(pts);
  EXPECT_EQ(root.only("Piece").attribute("NumberOfPoints"), "0");
  EXPECT_TRUE(values_of<float>(root.only("Points").only("DataArray"), "Float32", 3).empty());
}

TEST(ReportVtu, FieldNamesAreEscaped) {
  const std::vector<double> one = {1.0};
  VtuPoints pts;
  pts.x_m = one;
  pts.y_m = one;
  pts.z_m = one;
  pts.scalars = {{"a<b & \"c\"", one, FloatPrecision::float64}};
  const Element root = parse_vtu(pts);
  EXPECT_EQ(values_of<double>(array_named(root, "a<b & \"c\""), "Float64", 1), one);
}

TEST(ReportVtu, InconsistentInputIsRejectedAndNoFileIsLeft) {
  ScratchDir dir;
  Snapshot s;
  VtuPoints pts = s.points();
  s.rho.pop_back();
  pts.scalars[0].values = s.rho;
  EXPECT_THROW(write_vtu_file(dir / "a.vtu", pts), std::invalid_argument);
  pts = s.points();
  pts.y_m = pts.y_m.first(2);
  EXPECT_THROW(write_vtu_file(dir / "a.vtu", pts), std::invalid_argument);
  pts = Snapshot().points();
  pts.integers[1].name = "kind";
  EXPECT_THROW(write_vtu_file(dir / "a.vtu", pts), std::invalid_argument);
  pts = Snapshot().points();
  pts.vectors[0].z = pts.vectors[0].z.first(1);
  EXPECT_THROW(write_vtu_file(dir / "a.vtu", pts), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(ReportVtu, SelectionWritesTheListedPointsInItsOrder) {
  const Snapshot s;
  VtuPoints pts = s.points();
  const std::vector<std::uint32_t> selection = {2, 0};
  pts.selection = selection;
  EXPECT_EQ(pts.size(), 2U);
  const Element root = parse_vtu(pts);
  EXPECT_EQ(root.only("Piece").attribute("NumberOfPoints"), "2");
  EXPECT_EQ(values_of<double>(root.only("Points").only("DataArray"), "Float64", 3),
            (std::vector<double>{-2.25, 0.3, 3.0, 0.0, 0.1, 1e-3}));
  EXPECT_EQ(values_of<std::uint8_t>(array_named(root, "kind"), "UInt8", 1),
            (std::vector<std::uint8_t>{1, 0}));
  EXPECT_EQ(values_of<std::uint32_t>(array_named(root, "id"), "UInt32", 1),
            (std::vector<std::uint32_t>{0, 7}));
  EXPECT_EQ(values_of<double>(array_named(root, "p_Pa"), "Float64", 1),
            (std::vector<double>{-5.0, 101325.0}));
  EXPECT_EQ(values_of<float>(array_named(root, "v_m_s"), "Float32", 3),
            (std::vector<float>{3.0F, -3.0F, 0.3F, 1.0F, -1.0F, 0.1F}));
  EXPECT_EQ(values_of<std::int32_t>(array_named(root, "connectivity"), "Int32", 1),
            (std::vector<std::int32_t>{0, 1}));
  const std::vector<std::uint32_t> outside = {0, 3};
  pts.selection = outside;
  std::ostringstream out;
  EXPECT_THROW(write_vtu(out, pts), std::invalid_argument);
}

// vtu_file_bytes() is the size of the document write_vtu() writes, for any count of points
// (each base64 tail length), with and without a time, a selection or Float32 positions.
TEST(ReportVtu, FileBytesAreThoseWritten) {
  for (const std::size_t n : {0, 1, 2, 3, 4, 5, 1000, 4097}) {
    std::vector<double> a(n), b(n), c(n);
    std::vector<std::uint8_t> k(n);
    std::vector<std::uint16_t> g(n);
    std::vector<std::uint32_t> id(n), every_other;
    for (std::size_t i = 0; i < n; ++i) {
      a[i] = 0.5 * static_cast<double>(i), b[i] = -a[i], c[i] = 1.0 / (1.0 + a[i]);
      id[i] = static_cast<std::uint32_t>(i);
      if (i % 2 == 0) every_other.push_back(static_cast<std::uint32_t>(i));
    }
    for (int variant = 0; variant < 4; ++variant) {
      VtuPoints pts;
      pts.x_m = a;
      pts.y_m = b;
      pts.z_m = c;
      pts.scalars = {{"rho_kg_m3", a, FloatPrecision::float32},
                     {"p_Pa", b, FloatPrecision::float64}};
      pts.vectors = {{"v_m_s", a, b, c, FloatPrecision::float32},
                     {"n & m", c, b, a, FloatPrecision::float64}};
      pts.integers = {{"kind", std::span<const std::uint8_t>(k)},
                      {"group", std::span<const std::uint16_t>(g)},
                      {"id", std::span<const std::uint32_t>(id)}};
      if (variant & 1) pts.time_s = 12.5;
      if (variant & 2) {
        pts.selection = every_other;
        pts.position_precision = FloatPrecision::float32;
      }
      std::ostringstream out;
      write_vtu(out, pts);
      EXPECT_EQ(out.str().size(), vtu_file_bytes(layout_of(pts))) << n << " " << variant;
    }
  }
}

TEST(ReportVtu, FileIsWrittenAtomically) {
  ScratchDir dir;
  const Snapshot s;
  write_vtu_file(dir / "a.vtu", s.points());
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"a.vtu"});
  const Element root = XmlReader(read_file(dir / "a.vtu")).document();
  EXPECT_EQ(root.only("Piece").attribute("NumberOfPoints"), "3");
}

struct PvdDataSet {
  double time_s;
  std::string file;
};

std::vector<PvdDataSet> read_pvd(const std::filesystem::path& path) {
  const Element root = XmlReader(read_file(path)).document();
  EXPECT_EQ(root.name, "VTKFile");
  EXPECT_EQ(root.attribute("type"), "Collection");
  std::vector<PvdDataSet> sets;
  for (const Element* set : root.only("Collection").find_all("DataSet")) {
    sets.push_back({std::stod(set->attribute("timestep")), set->attribute("file")});
  }
  return sets;
}

TEST(ReportPvd, ListsSnapshotsInOrderAfterEachOne) {
  ScratchDir dir;
  const Snapshot s;
  PvdIndex index(dir / "run.pvd");
  EXPECT_TRUE(read_pvd(dir / "run.pvd").empty());  // valid before the first snapshot

  const std::vector<double> times = {0.0, 0.1, 1.0 / 3.0};
  for (std::size_t k = 0; k < times.size(); ++k) {
    const std::string file = "snapshots/step_" + std::to_string(k) + ".vtu";
    index.add_snapshot(times[k], file, s.points());
    const auto sets = read_pvd(dir / "run.pvd");
    ASSERT_EQ(sets.size(), k + 1);
    for (std::size_t j = 0; j <= k; ++j) {
      EXPECT_EQ(sets[j].time_s, times[j]);
      EXPECT_EQ(sets[j].file, "snapshots/step_" + std::to_string(j) + ".vtu");
      EXPECT_TRUE(std::filesystem::exists(dir / sets[j].file));
    }
  }
  ASSERT_EQ(index.entries().size(), 3U);
  EXPECT_EQ(index.entries()[2].file, "snapshots/step_2.vtu");
  // The snapshot carries its own time too.
  const Element snap = XmlReader(read_file(dir / "snapshots/step_2.vtu")).document();
  EXPECT_EQ(values_of<double>(array_named(snap, "TimeValue"), "Float64", 1),
            std::vector<double>{1.0 / 3.0});
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"run.pvd", "snapshots"}));
}

struct PvdPart {
  std::string timestep, part, file;
};

TEST(ReportPvd, ListsTheStaticPartsAtEveryTimestep) {
  ScratchDir dir;
  const Snapshot s;
  PvdIndex index(dir / "run.pvd", {"snapshots/boundary.vtu"});
  index.add_snapshot(0.0, "snapshots/a.vtu", s.points());
  index.add_snapshot(0.5, "snapshots/b.vtu", s.points());
  std::vector<PvdPart> parts;
  const Element root = XmlReader(read_file(dir / "run.pvd")).document();
  for (const Element* set : root.only("Collection").find_all("DataSet")) {
    parts.push_back({set->attribute("timestep"), set->attribute("part"), set->attribute("file")});
  }
  ASSERT_EQ(parts.size(), 4U);
  const char* files[] = {"snapshots/a.vtu", "snapshots/boundary.vtu", "snapshots/b.vtu",
                         "snapshots/boundary.vtu"};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(parts[k].timestep, k < 2 ? "0" : "0.5");
    EXPECT_EQ(parts[k].part, k % 2 == 0 ? "0" : "1");
    EXPECT_EQ(parts[k].file, files[k]);
  }
  EXPECT_EQ(index.entries().size(), 2U);  // the snapshots; the parts are not entries
  EXPECT_THROW(PvdIndex(dir / "other.pvd", {dir / "boundary.vtu"}), std::invalid_argument);
}

TEST(ReportPvd, RejectsTimesOutOfOrderAndAbsolutePaths) {
  ScratchDir dir;
  PvdIndex index(dir / "run.pvd");
  write_file_atomic(dir / "a.vtu", "");
  index.add(1.0, "a.vtu");
  EXPECT_THROW(index.add(1.0, "a.vtu"), std::invalid_argument);
  EXPECT_THROW(index.add(0.5, "a.vtu"), std::invalid_argument);
  EXPECT_THROW(index.add(std::nan(""), "a.vtu"), std::invalid_argument);
  EXPECT_THROW(index.add(2.0, dir / "a.vtu"), std::invalid_argument);
  EXPECT_THROW(index.add_snapshot(0.5, "b.vtu", Snapshot().points()), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "b.vtu"));  // checked before writing
  EXPECT_EQ(index.entries().size(), 1U);
  EXPECT_EQ(read_pvd(dir / "run.pvd").size(), 1U);
}

}  // namespace
}  // namespace pierflow::report
