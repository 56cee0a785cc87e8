#include "pierflow/sph/solver.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <ostream>

#include "pierflow/sph/time_step.hpp"
#include "solver_state.hpp"
#include "step_pick.hpp"

namespace pierflow::sph {

namespace {

void check_settings(const SolverSettings& s, const ParticleSet& initial) {
  auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(what);
  };
  require(s.dx_m > 0.0, "particle spacing dx must be positive");
  if (!(s.h_over_dx >= kMinHOverDx && s.h_over_dx <= kMaxHOverDx)) {
    throw std::invalid_argument(
        fmt::format("h/dx must lie in [{:g}, {:g}]", kMinHOverDx, kMaxHOverDx));
  }
  require(s.rho0_kg_m3 > 0.0, "reference density must be positive");
  require(s.c0_m_s > 0.0, "speed of sound must be positive");
  require(s.eta_b_Pa_s >= 0.0, "viscosity must not be negative");
  require(s.friction >= 0.0 && s.cohesion_Pa >= 0.0, "friction and cohesion must not be negative");
  require(s.papanastasiou_m_s > 0.0, "the regularisation exponent must be positive");
  require(s.eta_max_Pa_s >= s.eta_b_Pa_s, "the viscosity cap must not be below the viscosity");
  require(s.cfl_acoustic > 0.0 && s.cfl_force > 0.0 && s.cfl_viscous > 0.0,
          "time-step coefficients must be positive");
  require(s.shepard_interval >= 0, "the Shepard interval must not be negative");
  require(s.min_dt_ratio >= 0.0 && s.min_dt_ratio < 1.0, "the time-step floor must lie in [0, 1)");
  require(s.neighbour_skin >= 0.0 && s.neighbour_skin <= 1.0,
          "the neighbour skin must lie in [0, 1] of the support");
  require(s.smagorinsky_cs >= 0.0, "the Smagorinsky constant must not be negative");
  require(s.implicit_tolerance > 0.0 && s.implicit_max_iterations > 0,
          "the implicit viscous solve needs a positive tolerance and iteration limit");
  require(initial.size() > 0, "a run needs particles");
  const InletSettings& in = s.inlet;
  std::size_t reserve = 0;
  if (in.enabled()) {
    in.check();
    // the fluid beside the section has its full support of buffer particles behind it
    const double support = support_over_h(s.kernel) * s.h_over_dx * s.dx_m;
    if (!(in.buffer_layers * s.dx_m >= support))
      throw std::invalid_argument(
          fmt::format("inflow section: {} buffer layers of {:g} m are shorter than the kernel "
                      "support, {:g} m",
                      in.buffer_layers, s.dx_m, support));
    // the buffer lies in the domain: from its rear to the section, at every section point
    for (const double s_m : {-static_cast<double>(in.buffer_layers) * s.dx_m, 0.0}) {
      for (const auto& q : in.points) {
        const double p[3] = {in.origin_m[0] + s_m * in.direction[0] - q[0] * in.direction[1],
                             in.origin_m[1] + s_m * in.direction[1] + q[0] * in.direction[0], q[1]};
        for (int a = 0; a < 3; ++a)
          if (!s.domain.periodic[a] && !(p[a] >= s.domain.lo[a] && p[a] <= s.domain.hi[a]))
            throw std::invalid_argument(fmt::format(
                "inflow section: its buffer reaches ({:g}, {:g}, {:g}) m, outside the domain", p[0],
                p[1], p[2]));
      }
    }
    reserve = in.reserve_count(s.dx_m);
  }
  require(initial.size() + reserve < 0xFFFFFFFFu, "too many particles");
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (!(initial.rho[i] > 0.0)) throw std::invalid_argument("initial densities must be positive");
    // the wall laws (no-slip mirror, dynamic boundary) take every boundary particle at rest
    if (initial.kind[i] == Kind::boundary &&
        (initial.vx[i] != 0.0 || initial.vy[i] != 0.0 || initial.vz[i] != 0.0))
      throw std::invalid_argument("boundary particles must be at rest");
  }
}

// Reach of the neighbour lists and cell size of both grids: the support plus the Verlet skin,
// the skin narrowed where a periodic axis would otherwise have fewer than 3 cells (a skin of 0
// re-sorts every step; an axis shorter than 3 supports is refused by the grid).
double list_radius(const SolverSettings& s) {
  const double support = support_over_h(s.kernel) * s.h_over_dx * s.dx_m;
  double radius = support * (1.0 + s.neighbour_skin);
  for (int a = 0; a < 3; ++a)
    if (s.domain.periodic[a]) radius = std::min(radius, s.domain.length(a) / 3.0);
  return std::max(radius, support);
}

}  // namespace

Solver::Solver(const SolverSettings& settings, const ParticleSet& initial)
    : settings_(settings),
      effects_(EffectSet::from(settings)),
      fluid_grid_((check_settings(settings, initial), settings.domain), list_radius(settings)),
      wall_grid_(settings.domain, list_radius(settings)),
      h_(settings.h_over_dx * settings.dx_m),
      impl_(std::make_unique<Impl>()) {
  // the initial set, then an inflow section's reserve (inlet.hpp), ids in that order
  const std::size_t n0 = initial.size();
  const std::size_t reserve =
      settings.inlet.enabled() ? settings.inlet.reserve_count(settings.dx_m) : 0;
  const std::size_t n = n0 + reserve;
  store_.resize(n);
  store_.mass = settings.rho0_kg_m3 * settings.dx_m * settings.dx_m * settings.dx_m;
  store_.fluid_count = initial.count(Kind::fluid);
  store_.reserve_end = store_.wall_begin = store_.fluid_count + reserve;
  // fluid first, then the reserve, then boundary particles, each in the order of its set
  std::size_t next_fluid = 0, next_wall = store_.wall_begin;
  for (std::size_t src = 0; src < n0; ++src) {
    const std::size_t i = initial.kind[src] == Kind::fluid ? next_fluid++ : next_wall++;
    store_.x[i] = initial.x[src], store_.y[i] = initial.y[src], store_.z[i] = initial.z[src];
    store_.vx[i] = store_.vhx[i] = initial.vx[src];
    store_.vy[i] = store_.vhy[i] = initial.vy[src];
    store_.vz[i] = store_.vhz[i] = initial.vz[src];
    store_.rho[i] = store_.rho_half[i] = initial.rho[src];
    store_.nx[i] = initial.nx[src], store_.ny[i] = initial.ny[src], store_.nz[i] = initial.nz[src];
    store_.depth[i] = initial.depth[src];
    store_.kind[i] = initial.kind[src];
    store_.group[i] = initial.group[src];
    store_.id[i] = static_cast<std::uint32_t>(src);
    store_.eta[i] = settings.eta_b_Pa_s;
  }
  // the reserve waits, inert, at the section (its place matters to no pass)
  for (std::size_t k = 0; k < reserve; ++k) {
    const std::size_t i = store_.fluid_count + k;
    store_.x[i] = settings.inlet.origin_m[0], store_.y[i] = settings.inlet.origin_m[1];
    store_.z[i] = settings.inlet.points.front()[1];
    store_.rho[i] = store_.rho_half[i] = settings.rho0_kg_m3;
    store_.kind[i] = Kind::reserve;
    store_.id[i] = static_cast<std::uint32_t>(n0 + k);
    store_.eta[i] = settings.eta_b_Pa_s;
  }
  // Wrap periodic coordinates; each rebuild of the neighbour lists wraps them again.
  const Domain& d = settings.domain;
  Field<double>* pos[3] = {&store_.x, &store_.y, &store_.z};
  for (int a = 0; a < 3; ++a) {
    if (!d.periodic[a]) continue;
    const double len = d.length(a);
    for (double& q : *pos[a]) q = d.lo[a] + std::fmod(std::fmod(q - d.lo[a], len) + len, len);
  }
  // Boundary particles never move: bin and sort them once.
  const std::size_t nf = store_.wall_begin;
  wall_grid_.bin(std::span(store_.x).subspan(nf), std::span(store_.y).subspan(nf),
                 std::span(store_.z).subspan(nf));
  store_.permute(wall_grid_.order(), nf, impl_->scratch);
  // the inflow section's buffer at t = 0, from the front of the reserve
  if (settings.inlet.enabled()) inlet_fill();
  impl_->xb = store_.x, impl_->yb = store_.y, impl_->zb = store_.z;
  impl_->repels.assign(n, 0.0f);
  for (std::size_t j = nf; j < n; ++j) {
    const std::uint16_t g = store_.group[j];
    impl_->repels[j] = g < 64 && ((settings.repulsive_groups >> g) & 1u) ? 1.0f : 0.0f;
  }
  impl_->list_radius_m = list_radius(settings);
  impl_->step = settings.kernel == KernelKind::cubic_spline ? pick_cubic_spline_step(effects_)
                                                            : pick_wendland_c2_step(effects_);
}

Solver::~Solver() = default;

void Solver::step() {
  impl_->step(*this);
}

void Solver::set_probe_groups(std::vector<std::uint16_t> groups) {
  probe_groups_ = std::move(groups);
  probe_sites_.clear();
  probed_particles_.clear();
  probed_forces_.clear();
  for (std::size_t j = store_.wall_begin; j < store_.size(); ++j) {
    const auto it = std::find(probe_groups_.begin(), probe_groups_.end(), store_.group[j]);
    if (it == probe_groups_.end()) continue;
    const auto slot = static_cast<std::uint32_t>(it - probe_groups_.begin());
    probe_sites_.push_back({wall_grid_.cell_of(store_.x[j], store_.y[j], store_.z[j]),
                            static_cast<std::uint32_t>(j), slot});
    probed_particles_.push_back({store_.id[j], slot, {store_.x[j], store_.y[j], store_.z[j]}});
  }
  probed_forces_.assign(probe_sites_.size(), {0.0, 0.0, 0.0});
}

double Solver::dt_estimate() const {
  if (settings_.fixed_dt_s > 0.0) return settings_.fixed_dt_s;
  const TimeStepLimits limits(settings_);
  double dt = limits.acoustic_s(0.0);
  if (effects_.viscous_stress && !effects_.implicit_viscosity) {
    const double eta_max = effects_.yield_stress ? settings_.eta_max_Pa_s : settings_.eta_b_Pa_s;
    if (eta_max > 0.0) dt = std::min(dt, limits.viscous_s(eta_max));
  }
  return dt;
}

namespace {

// Format 4 adds the state of an inflow section (the end of its reserve, its counts and the
// place of its buffer's rear layer) after the fields of format 3; a run without an inlet also
// continues a checkpoint of format 3, which is format 4 without them. Format 3 adds the excluded
// fluid's effective viscosity, which its snapshots show.
constexpr char kCheckpointMagic[16] = "pierflow-state4";
constexpr char kCheckpointMagic3[16] = "pierflow-state3";
constexpr std::size_t kMagicStem = 14;  // "pierflow-state", then the format's digit

template <class T>
void write_raw(std::ostream& out, const T* data, std::size_t count) {
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
}
template <class T>
void read_raw(std::istream& in, T* data, std::size_t count) {
  in.read(reinterpret_cast<char*>(data), static_cast<std::streamsize>(sizeof(T) * count));
  if (!in) throw std::runtime_error("checkpoint is truncated");
}

}  // namespace

void Solver::save_state(std::ostream& out) const {
  const std::uint64_t header[4] = {store_.size(), store_.wall_begin, store_.fluid_count,
                                   static_cast<std::uint64_t>(steps_)};
  out.write(kCheckpointMagic, sizeof kCheckpointMagic);
  write_raw(out, header, 4);
  const double scalars[3] = {store_.mass, time_s_, dt_s_};
  write_raw(out, scalars, 3);
  const std::int32_t limit = static_cast<std::int32_t>(dt_limit_);
  write_raw(out, &limit, 1);
  store_.for_each_persistent([&](const auto& v) { write_raw(out, v.data(), v.size()); });
  // the neighbour lists' build positions, so that a resumed run rebuilds the very same lists
  const std::uint8_t rebuild = impl_->rebuild;
  write_raw(out, &rebuild, 1);
  write_raw(out, &impl_->max_move2, 1);
  for (const Field<double>* v : {&impl_->xb, &impl_->yb, &impl_->zb})
    write_raw(out, v->data(), store_.wall_begin);
  // the excluded fluid keeps its last effective viscosity (the active fluid's is recomputed)
  write_raw(out, store_.eta.data() + store_.fluid_count, store_.wall_begin - store_.fluid_count);
  // the inflow section (the reserve's end is the active fluid's without one)
  const Impl::Inlet& inlet = impl_->inlet;
  const std::uint64_t counts[3] = {store_.reserve_end, inlet.entered, inlet.in_buffer};
  write_raw(out, counts, 3);
  write_raw(out, &inlet.rear_s_m, 1);
  if (!out) throw std::runtime_error("could not write the checkpoint");
}

void Solver::load_state(std::istream& in) {
  char magic[sizeof kCheckpointMagic];
  in.read(magic, sizeof magic);
  if (!in || !std::equal(magic, magic + kMagicStem, kCheckpointMagic))
    throw std::runtime_error("not a pierflow checkpoint");
  // format 3: format 4 without the inflow section, for a run without one
  const bool format3 = std::equal(magic, magic + sizeof magic, kCheckpointMagic3);
  if (format3 && settings_.inlet.enabled())
    throw std::runtime_error(
        "a checkpoint of format 3, which keeps no inflow section, cannot resume a run with one");
  if (!format3 && !std::equal(magic, magic + sizeof magic, kCheckpointMagic))
    throw std::runtime_error(fmt::format(
        "a checkpoint of format {} of an older pierflow, which this one (format {}) cannot resume",
        magic[kMagicStem], kCheckpointMagic[kMagicStem]));
  std::uint64_t header[4];
  read_raw(in, header, 4);
  double scalars[3];
  read_raw(in, scalars, 3);
  if (header[0] != store_.size() || header[1] != store_.wall_begin || header[2] > header[1] ||
      scalars[0] != store_.mass)
    throw std::runtime_error(
        fmt::format("checkpoint of another run: {} particles ({} fluid), this run has {} ({})",
                    header[0], header[1], store_.size(), store_.wall_begin));
  std::int32_t limit;
  read_raw(in, &limit, 1);
  if (limit < 0 || limit > static_cast<std::int32_t>(DtLimit::fixed))
    throw std::runtime_error("checkpoint is corrupt");
  // Read into a copy, so that a truncated or foreign stream leaves this solver as it was.
  ParticleStore loaded = store_;
  loaded.for_each_persistent([&](auto& v) { read_raw(in, v.data(), v.size()); });
  std::uint8_t rebuild;
  double max_move2;
  read_raw(in, &rebuild, 1);
  read_raw(in, &max_move2, 1);
  Field<double> xb = impl_->xb, yb = impl_->yb, zb = impl_->zb;
  for (Field<double>* v : {&xb, &yb, &zb}) read_raw(in, v->data(), store_.wall_begin);
  read_raw(in, loaded.eta.data() + header[2], loaded.wall_begin - header[2]);
  std::uint64_t counts[3] = {header[2], 0, 0};
  double rear_s_m = 0.0;
  if (!format3) {
    read_raw(in, counts, 3);
    read_raw(in, &rear_s_m, 1);
  }
  if (counts[0] < header[2] || counts[0] > header[1] ||
      (!settings_.inlet.enabled() && counts[0] != header[2]))
    throw std::runtime_error("checkpoint is corrupt: its reserve does not fit the store");
  for (std::size_t i = loaded.wall_begin; i < loaded.size(); ++i) {
    if (loaded.kind[i] != Kind::boundary || loaded.x[i] != store_.x[i] ||
        loaded.y[i] != store_.y[i] || loaded.z[i] != store_.z[i])
      throw std::runtime_error("checkpoint of another run: its walls differ from this run's");
  }
  store_ = std::move(loaded);
  store_.fluid_count = header[2];
  store_.reserve_end = counts[0];
  impl_->inlet.entered = counts[1];
  impl_->inlet.in_buffer = counts[2];
  impl_->inlet.rear_s_m = rear_s_m;
  steps_ = static_cast<long>(header[3]);
  time_s_ = scalars[1];
  dt_s_ = scalars[2];
  dt_limit_ = static_cast<DtLimit>(limit);
  probe_requested_ = false;
  impl_->xb = std::move(xb), impl_->yb = std::move(yb), impl_->zb = std::move(zb);
  impl_->max_move2 = max_move2;
  // Lists pending a rebuild at the save are rebuilt as usual; otherwise they are first restored
  // from the saved build positions, in the saved order, as the saved run had them, and rebuilt
  // when the saved displacement says so.
  impl_->rebuild = rebuild != 0;
  impl_->keep_listed = rebuild == 0;
  // which walls were live is not saved: all are, for the first step
  impl_->wet_cells.clear();
  impl_->all_walls_live = true;
}

long Solver::list_rebuilds() const {
  return impl_->rebuilds;
}

std::size_t Solver::neighbour_entries() const {
  return impl_->list.entries();
}

std::size_t Solver::memory_bytes() const {
  std::size_t bytes = 0;
  auto add = [&](const auto& v) { bytes += v.capacity() * sizeof(v[0]); };
  const ParticleStore& P = store_;
  const Impl& im = *impl_;
  P.for_each_persistent(add);
  P.for_each_derived(add);
  for (const Field<double>* v : {&im.xb, &im.yb, &im.zb, &im.scratch, &im.acc, &im.eta_wall})
    add(*v);
  add(im.repels), add(im.wall_cells), add(im.wet_cells), add(im.live_walls);
  // the implicit viscous step: its matrix, right-hand side, solution and scratch
  const ViscousMatrix& C = im.viscous_matrix;
  add(C.col), add(C.coef), add(C.count), add(C.diag);
  for (const Field<double>* v :
       {&im.bx, &im.by, &im.bz, &im.wx, &im.wy, &im.wz, &im.viscous_work.w, &im.viscous_work.b,
        &im.viscous_work.r, &im.viscous_work.z, &im.viscous_work.p, &im.viscous_work.q})
    add(*v);
  add(im.viscous_work.partial);
  return bytes + fluid_grid_.bytes() + wall_grid_.bytes() + impl_->list.bytes();
}

void Solver::report_collapsed_step(double dt, std::size_t i) const {
  const ParticleStore& P = store_;
  throw InstabilityError(
      fmt::format("numerical instability at step {}, t = {:.6g} s: the time step collapsed to "
                  "{:.3g} s ({:.2g} of the {:.3g} s the spacing allows); fluid particle {} at "
                  "({:.6g}, {:.6g}, {:.6g}) m has the largest acceleration, ({:.6g}, {:.6g}, "
                  "{:.6g}) m/s^2",
                  steps_, time_s_, dt, dt / dt_estimate(), dt_estimate(), P.id[i], P.x[i], P.y[i],
                  P.z[i], P.ax[i], P.ay[i], P.az[i]),
      steps_, time_s_, P.id[i]);
}

void Solver::report_unconverged_solve(int iterations, double residual_m_s2,
                                      double tolerance_m_s2) const {
  throw SolveError(
      fmt::format("the implicit viscous solve did not converge at step {}, t = {:.6g} s: after {} "
                  "conjugate-gradient iterations the largest momentum residual of a fluid "
                  "particle is {:.3g} m/s^2, above the tolerance {:.3g} m/s^2 "
                  "(implicit_tolerance x |g|); the velocity is not advanced",
                  steps_, time_s_, iterations, residual_m_s2, tolerance_m_s2),
      steps_, time_s_, iterations, residual_m_s2);
}

void Solver::report_instability(std::size_t i) const {
  const ParticleStore& P = store_;
  const char* kind = P.kind[i] == Kind::boundary ? "boundary" : "fluid";
  throw InstabilityError(
      fmt::format("numerical instability at step {}, t = {:.6g} s: {} particle {} has position "
                  "({:.6g}, {:.6g}, {:.6g}) m, velocity ({:.6g}, {:.6g}, {:.6g}) m/s, density "
                  "{:.6g} kg/m^3 (rho0 = {:.6g}, allowed deviation {:.0f} %)",
                  steps_, time_s_, kind, P.id[i], P.x[i], P.y[i], P.z[i], P.vx[i], P.vy[i], P.vz[i],
                  P.rho[i], settings_.rho0_kg_m3, 100.0 * settings_.max_density_deviation),
      steps_, time_s_, P.id[i]);
}

}  // namespace pierflow::sph
