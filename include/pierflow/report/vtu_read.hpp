#pragma once
// Reads particle snapshots written by write_vtu() back (vtu.hpp): the binary base64 DataArrays
// of a VTK XML UnstructuredGrid, little-endian, header_type UInt32. Only what a reader of a run
// directory needs: named arrays as doubles, one value per component.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace pierflow::report {

struct VtuArray {
  std::string type;            // VTK type name: Float32, Float64, UInt8, UInt16, UInt32, Int32
  std::size_t components = 1;  // NumberOfComponents (interleaved per point)
  std::vector<double> values;  // every value converted to double
};

struct VtuSnapshot {
  std::size_t points = 0;
  std::optional<double> time_s;  // FieldData TimeValue, if present
  std::vector<double> x_m, y_m, z_m;
  std::map<std::string, VtuArray> point_data;  // the PointData arrays that were asked for
};

// Reads `path`. `fields` names the PointData arrays to decode (others are skipped unread);
// positions are always decoded. Throws std::runtime_error naming the file for a malformed
// document, an unsupported encoding or a missing field, std::system_error if unreadable.
VtuSnapshot read_vtu_file(const std::filesystem::path& path,
                          const std::vector<std::string>& fields);

// The (time, file, part) entries of a ParaView collection (.pvd) written by PvdIndex, in file
// order; `file` is resolved against the directory of the .pvd. A run's index lists at every time
// its snapshot as part 0 and the fixed boundary as part 1 (docs/output-format.md): a reader of
// the snapshots takes the entries of part 0.
struct PvdFileEntry {
  double time_s;
  std::filesystem::path file;
  int part = 0;  // the DataSet's `part`; 0 when it has none
};
std::vector<PvdFileEntry> read_pvd_file(const std::filesystem::path& path);

}  // namespace pierflow::report
