#pragma once
// Particle snapshots for ParaView: VTK XML UnstructuredGrid files (.vtu) with one vertex cell
// per point, and a ParaView collection (.pvd) indexing the snapshots of a run by time.
//
// Encoding (VTK XML file format, version 1.0): byte_order="LittleEndian", header_type="UInt32",
// every DataArray format="binary", i.e. inline base64 of one UInt32 byte count followed by the
// raw little-endian values, both in a single base64 stream (as VTK's own writer does). Vector
// components are interleaved per point (x0 y0 z0 x1 ...). Each DataArray is limited to
// 4 GiB - 1 bytes, about 178 million points for Float64 positions.
//
// Input is plain structure-of-arrays; nothing here knows the solver.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace pierflow::report {

enum class FloatPrecision : std::uint8_t { float32, float64 };

struct VtuScalarField {
  std::string name;  // shown in ParaView, with unit: "rho_kg_m3"
  std::span<const double> values;
  FloatPrecision precision = FloatPrecision::float32;
};

struct VtuVectorField {
  std::string name;  // "v_m_s"
  std::span<const double> x, y, z;
  FloatPrecision precision = FloatPrecision::float32;
};

// Integer point data (particle kind, boundary group, particle id), written in its own width.
// For an enum store, view its bytes: std::span(reinterpret_cast<const std::uint8_t*>(p), n).
using VtuIntegerValues =
    std::variant<std::span<const std::uint8_t>, std::span<const std::uint16_t>,
                 std::span<const std::uint32_t>, std::span<const std::int32_t>>;

struct VtuIntegerField {
  std::string name;  // "kind"
  VtuIntegerValues values;
};

// One snapshot. Every span must hold one value per element of the input arrays; field names
// must be non-empty and distinct. The points written are every element, or, when `selection`
// is not empty, the elements it lists, in its order (each index below the arrays' size).
struct VtuPoints {
  std::span<const double> x_m, y_m, z_m;  // positions, m
  std::span<const std::uint32_t> selection;
  FloatPrecision position_precision = FloatPrecision::float64;
  std::vector<VtuScalarField> scalars;
  std::vector<VtuVectorField> vectors;
  std::vector<VtuIntegerField> integers;
  // Simulated time of the snapshot, s; written as the FieldData array "TimeValue" that
  // ParaView uses when a .vtu is opened without its .pvd.
  std::optional<double> time_s;

  // Points written.
  std::size_t size() const { return selection.empty() ? x_m.size() : selection.size(); }
};

// Writes the .vtu document to `out`. Throws std::invalid_argument for inconsistent input.
void write_vtu(std::ostream& out, const VtuPoints& points);

// Writes the .vtu file atomically.
void write_vtu_file(const std::filesystem::path& path, const VtuPoints& points);

// What a .vtu holds without its values: enough to know its size before it is written.
enum class VtuValueType : std::uint8_t { float32, float64, uint8, uint16, uint32, int32 };
struct VtuFieldLayout {
  std::string name;
  VtuValueType type = VtuValueType::float32;
  std::size_t components = 1;
};
struct VtuLayout {
  std::size_t points = 0;
  FloatPrecision position_precision = FloatPrecision::float64;
  std::vector<VtuFieldLayout> fields;  // the PointData arrays, in the order they are written
  bool time = false;                   // a FieldData TimeValue
};
// The layout of `points` as write_vtu() writes them (scalars, vectors, then integers).
VtuLayout layout_of(const VtuPoints& points);
// The exact size in bytes of the document write_vtu() writes for points of this layout.
std::uintmax_t vtu_file_bytes(const VtuLayout& layout);

struct PvdEntry {
  double time_s;
  std::filesystem::path file;  // relative to the directory of the .pvd
};

// The ParaView collection of a run's snapshots. The .pvd is rewritten atomically on every
// add(), so an interrupted run leaves an index of exactly the snapshots that were completed.
// Every timestep lists its snapshot as part 0 and then each of `static_parts` (files that do not
// change over the run, such as the fixed boundary) as parts 1, 2, ..., so that ParaView shows
// them at every time.
class PvdIndex {
 public:
  // Creates (or replaces) the index at `pvd_path` with no entries.
  explicit PvdIndex(std::filesystem::path pvd_path,
                    std::vector<std::filesystem::path> static_parts = {});
  // Rewrites the index at `pvd_path` with `entries` (snapshots already on disk, e.g. those a
  // checkpoint recorded); the same checks as add().
  PvdIndex(std::filesystem::path pvd_path, std::vector<PvdEntry> entries,
           std::vector<std::filesystem::path> static_parts = {});

  // Records a snapshot already on disk at `file` (relative to the .pvd's directory). Times
  // must be finite and strictly increasing; throws std::invalid_argument otherwise.
  void add(double time_s, const std::filesystem::path& file);
  // Writes `points` with TimeValue = time_s to `file` (relative to the .pvd's directory;
  // parent directories are created), then records it.
  void add_snapshot(double time_s, const std::filesystem::path& file, VtuPoints points);

  const std::filesystem::path& path() const { return path_; }
  const std::vector<PvdEntry>& entries() const { return entries_; }
  const std::vector<std::filesystem::path>& static_parts() const { return static_parts_; }

 private:
  void check_entry(double time_s, const std::filesystem::path& file) const;
  void write() const;

  std::filesystem::path path_;
  std::vector<PvdEntry> entries_;
  std::vector<std::filesystem::path> static_parts_;
};

}  // namespace pierflow::report
