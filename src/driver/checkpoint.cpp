#include "pierflow/driver/checkpoint.hpp"

#include <fmt/format.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>

#include <nlohmann/json.hpp>

#include "pierflow/report/atomic_file.hpp"
#include "pierflow/rundir/layout.hpp"

namespace pierflow::driver {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// The format's number goes up whenever a checkpoint of the format before cannot be continued bit
// for bit. Format 4 belongs to runs whose snapshots hold the fluid and the piers, the walls and
// floors being written once to snapshots/boundary.vtu (format 3 runs wrote every particle in
// every snapshot); format 3 keeps the excluded fluid's effective viscosity, which its snapshots
// show (format 2 restored it as the material's); format 2 stores the particles sorted by cells
// numbered along the axis of fewest cells first (sph::CellGrid), format 1 sorted by cells
// numbered x first.
constexpr std::string_view kMagic = "pierflow run checkpoint 4\n";
struct OlderFormat {
  std::string_view line, why;
};
constexpr OlderFormat kOlderFormats[] = {
    {"pierflow run checkpoint 1\n",
     "it was written by an older pierflow (checkpoint format 1), whose particle order this "
     "build does not continue; start the run again"},
    {"pierflow run checkpoint 2\n",
     "it was written by an older pierflow (checkpoint format 2), which did not keep the "
     "viscosity of the fluid that left the domain, so its snapshots would not continue as they "
     "were; start the run again"},
    {"pierflow run checkpoint 3\n",
     "it was written by an older pierflow (checkpoint format 3), whose snapshots hold every "
     "particle where this build writes the walls and floors once (snapshots/boundary.vtu), so "
     "its run directory would not continue as it was; start the run again"},
};

// FNV-1a, 64 bits (Fowler, Noll & Vo; IETF draft-eastlake-fnv): detects a damaged file.
std::uint64_t fnv1a(std::string_view bytes) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (const char c : bytes) {
    hash ^= static_cast<unsigned char>(c);
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

void put_u64(std::string& out, std::uint64_t value) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((value >> (8 * i)) & 0xff));
}

std::uint64_t get_u64(std::string_view bytes, std::size_t at) {
  std::uint64_t value = 0;
  for (int i = 0; i < 8; ++i) {
    value |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  }
  return value;
}

template <class Enum>
json optional_name(const std::optional<Enum>& v) {
  return v ? json(std::string(site::to_string(*v))) : json(nullptr);
}

json optional_number(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

// The enum value `v` names; nothing for null.
template <class Enum, std::size_t N>
std::optional<Enum> name_of(const json& v, const std::array<std::string_view, N>& names) {
  if (v.is_null()) return std::nullopt;
  const std::string name = v.get<std::string>();
  for (std::size_t k = 0; k < N; ++k) {
    if (names[k] == name) return static_cast<Enum>(k);
  }
  throw std::runtime_error("unknown setting " + name);
}

std::optional<double> number_of(const json& v) {
  if (v.is_null()) return std::nullopt;
  return v.get<double>();
}

json request_json(const RunRequest& r) {
  return {{"site_file", r.site_file.string()},
          {"preset", optional_name(r.preset)},
          {"dx_m", optional_number(r.dx_m)},
          {"duration_s", optional_number(r.duration_s)},
          {"kernel", optional_name(r.kernel)},
          {"h_over_dx", optional_number(r.h_over_dx)},
          {"eta_max_Pa_s", optional_number(r.eta_max_Pa_s)},
          {"viscous_step", r.viscous_scheme ? json(std::string(to_string(*r.viscous_scheme)))
                                            : json(nullptr)},
          {"solver_tolerance", optional_number(r.implicit_tolerance)},
          {"closure", optional_name(r.closure)},
          {"artificial_viscosity_alpha", optional_number(r.artificial_viscosity_alpha)},
          {"threads", r.threads}};
}

RunRequest request_of(const json& j) {
  // A key added after the first checkpoints were written: null when they lack it.
  auto later = [&j](const char* key) { return j.value(key, json(nullptr)); };
  RunRequest r;
  r.site_file = j.at("site_file").get<std::string>();
  r.preset = name_of<site::Preset>(j.at("preset"), site::kPresetNames);
  r.dx_m = number_of(j.at("dx_m"));
  r.duration_s = number_of(j.at("duration_s"));
  r.kernel = name_of<site::Kernel>(later("kernel"), site::kKernelNames);
  r.h_over_dx = number_of(later("h_over_dx"));
  r.eta_max_Pa_s = number_of(later("eta_max_Pa_s"));
  if (const json v = later("viscous_step"); !v.is_null())
    r.viscous_scheme = parse_viscous_scheme(v.get<std::string>(), "checkpoint viscous_step");
  r.implicit_tolerance = number_of(later("solver_tolerance"));
  r.closure = name_of<site::TurbulenceClosure>(later("closure"), site::kTurbulenceClosureNames);
  r.artificial_viscosity_alpha = number_of(later("artificial_viscosity_alpha"));
  r.threads = j.at("threads").get<int>();
  return r;
}

}  // namespace

void write_checkpoint(const fs::path& run_dir, const RunCheckpoint& c) {
  json snapshots = json::array();
  for (const report::PvdEntry& e : c.snapshots.written) {
    snapshots.push_back({e.time_s, e.file.generic_string()});
  }
  json header = {{"request", request_json(c.request)},
                 {"steps", c.steps},
                 {"time_s", c.time_s},
                 {"wall_time_s", c.wall_time_s},
                 {"sampler", nullptr},
                 {"snapshots", {{"next_index", c.snapshots.next_index}, {"written", snapshots}}}};
  if (c.sampler) {
    header["sampler"] = {{"next_index", c.sampler->next_index},
                         {"rows", c.sampler->position.rows},
                         {"bytes", c.sampler->position.bytes}};
  }
  const std::string header_text = header.dump();
  std::string bytes(kMagic);
  bytes.reserve(kMagic.size() + header_text.size() + c.solver_state.size() + 24);
  put_u64(bytes, header_text.size());
  bytes += header_text;
  put_u64(bytes, c.solver_state.size());
  bytes += c.solver_state;
  put_u64(bytes, fnv1a(bytes));
  report::write_file_atomic(run_dir / rundir::kCheckpointFile, bytes);
}

RunCheckpoint read_checkpoint(const fs::path& file) {
  std::string bytes;
  try {
    bytes = report::read_file(file);
  } catch (const std::system_error& e) {
    throw InputError(
        fmt::format("{}: cannot read the checkpoint: {}", file.string(), e.code().message()));
  }
  auto corrupt = [&](std::string_view why) {
    return InputError(fmt::format("{}: not a usable checkpoint: {}", file.string(), why));
  };
  const std::string_view all(bytes);
  for (const OlderFormat& older : kOlderFormats) {
    if (all.starts_with(older.line)) throw corrupt(older.why);
  }
  if (!all.starts_with(kMagic)) throw corrupt("it does not start with the checkpoint line");
  if (all.size() < kMagic.size() + 24) throw corrupt("truncated");
  const std::size_t body = all.size() - 8;
  if (get_u64(all, body) != fnv1a(all.substr(0, body))) throw corrupt("its checksum fails");
  std::size_t at = kMagic.size();
  const std::uint64_t header_size = get_u64(all, at);
  at += 8;
  if (header_size > body - at - 8) throw corrupt("truncated header");
  const std::string_view header_text = all.substr(at, header_size);
  at += header_size;
  const std::uint64_t state_size = get_u64(all, at);
  at += 8;
  if (state_size != body - at) throw corrupt("the solver state has the wrong length");

  RunCheckpoint c;
  try {
    const json h = json::parse(header_text);
    c.request = request_of(h.at("request"));
    c.steps = h.at("steps").get<long>();
    c.time_s = h.at("time_s").get<double>();
    c.wall_time_s = h.at("wall_time_s").get<double>();
    if (const json& s = h.at("sampler"); !s.is_null()) {
      c.sampler = probe::PierSampler::State{
          s.at("next_index").get<long>(),
          {s.at("rows").get<std::size_t>(), s.at("bytes").get<std::uintmax_t>()}};
    }
    const json& snaps = h.at("snapshots");
    c.snapshots.next_index = snaps.at("next_index").get<long>();
    for (const json& e : snaps.at("written")) {
      c.snapshots.written.push_back({e.at(0).get<double>(), fs::path(e.at(1).get<std::string>())});
    }
  } catch (const std::exception& e) {
    throw corrupt(fmt::format("bad header: {}", e.what()));
  }
  c.solver_state = std::string(all.substr(at, state_size));
  return c;
}

}  // namespace pierflow::driver
