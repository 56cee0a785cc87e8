#pragma once
// The SPH step, templated on the kernel shape and the effect policy (see solver.hpp). Every
// particle receives its pair terms in an order fixed by the neighbour lists and their colour
// schedule (or by the sorted cell ranges), so results are bitwise identical for any number of
// threads.
//
// Active fluid particles [0, nf) and boundary particles [wall_begin, n) are binned in two grids of
// the same geometry (fluid that left the domain waits, inert, in between), so that a loop visits
// fluid and wall neighbours separately: wall-wall pairs (which change nothing, both particles
// being fixed) are never visited, and whether a pair involves a wall is known at compile time.
// The pair passes (Shepard of the fluid, strain rate, forces) walk Verlet half lists
// (neighbour_list.hpp), rebuilt with a re-sort only when a particle has moved half the skin: each
// pair is evaluated once and its equal and opposite parts go to both particles, in the colour
// schedule of the lists, so that no two threads add to one particle and every particle receives
// its terms in an order fixed by the lists alone. The Shepard filter of the walls and the probes
// walk the grids, whose cells are no smaller than support + skin, so they stay valid between
// rebuilds too.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <tuple>
#include <utility>
#include <vector>

#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "pierflow/sph/time_step.hpp"
#include "pierflow/sph/traversal.hpp"
#include "viscous_solve.hpp"

namespace pierflow::sph {

// Compile-time effect policy: one combination per instantiation of the step.
template <bool Viscous, bool Yield, bool ArtificialViscosity, bool Repulsion, bool Closure,
          bool Implicit>
struct Effects {
  static_assert(Viscous || !Yield, "a yield stress needs the viscous stress pass");
  static_assert(Viscous || !Closure, "an eddy viscosity needs the viscous stress pass");
  static_assert(Viscous || !Implicit, "an implicit viscous step needs the viscous term");
  static constexpr bool viscous = Viscous;
  static constexpr bool yield = Yield;
  static constexpr bool artificial_viscosity = ArtificialViscosity;
  static constexpr bool repulsion = Repulsion;
  static constexpr bool closure = Closure;
  // the viscous term by backward Euler (viscous_solve.hpp) instead of with the other forces
  static constexpr bool implicit = Implicit;
  // a per-particle effective viscosity from the strain rate (the strain-rate pass)
  static constexpr bool strain_rate = Yield || Closure;
};

using StepFn = void (*)(Solver&);

struct Solver::Impl {
  StepFn step = nullptr;
  Field<double> scratch;
  Field<double> acc;          // per-fluid accumulators of the pair passes
  std::vector<float> repels;  // 1 for a boundary particle of a repulsive group (eq. 19), else 0
  NeighbourList list;
  TaskBalance shepard_balance, strain_rate_balance, forces_balance;  // per pass: its costs differ
  // the implicit viscous step: its matrix (assembled by the momentum pass), scratch and balance
  ViscousMatrix viscous_matrix;
  ViscousSolveWork viscous_work;
  TaskBalance solve_balance;
  Field<double> bx, by, bz;  // right-hand side of the solve, m/s
  Field<double> wx, wy, wz;  // its solution, m/s
  // positions when the lists were built (boundary particles: their fixed positions), m
  Field<double> xb, yb, zb;
  double list_radius_m = 0.0;  // pairs listed: closer than support + skin, m
  double max_move2 = 0.0;      // largest squared displacement of a fluid particle since, m^2
  bool rebuild = true;         // the lists must be rebuilt before the next pass
  bool keep_listed = false;    // rebuild from xb (a loaded checkpoint) rather than the positions
  long rebuilds = 0;
  // The boundary particles whose density can change until the next rebuild (live walls, see
  // StepKernel::mark_live_walls), as index runs the threads share; every boundary particle is
  // live in the first step after the solver is built or a checkpoint loaded.
  std::vector<std::uint32_t> wall_cells;  // the cells holding boundary particles, in order
  std::vector<std::uint8_t> wet_cells;    // per wall cell: bit 0 fluid within a cell at this
                                          // build, bit 1 at the build before
  std::vector<NeighbourList::Run> live_walls;
  bool all_walls_live = true;
};

namespace detail {

// The equation of state (eq. 5) of particle i and the per-particle factors of the pair sums.
inline void set_pressure(ParticleStore& P, const TaitEos& eos, std::size_t i) {
  const double rho = P.rho[i];
  const double p = eos.pressure(rho);
  P.p[i] = p;
  P.p_rho2[i] = p / (rho * rho);
  P.vol[i] = P.mass / rho;
}

// Vectors of 4 and 2 doubles (GCC and Clang vector extensions): each operation acts lane by lane,
// rounded exactly as its scalar form, so that a sum kept in lanes is bitwise the sum kept in
// scalars. Lowered to SSE2 pairs or AVX registers as the build allows.
using V4 = double __attribute__((vector_size(4 * sizeof(double))));
using V2 = double __attribute__((vector_size(2 * sizeof(double))));

inline bool finite_all(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace detail

template <class Shape, class EffectsT>
struct StepKernel {
  // The acceleration of fluid particle i due to particle j (eqs. 15, 17, 19 and the optional
  // terms): one law shared by the momentum pass and the boundary probes (eq. 22), so that the
  // pier force is exactly what the fluid feels.
  struct PairLaw {
    PairLaw(const ParticleStore& P, const SolverSettings& st, const Kernel<Shape>& K,
            const float* repels)
        : K(K),
          vx(P.vx.data()),
          vy(P.vy.data()),
          vz(P.vz.data()),
          rho(P.rho.data()),
          vol(P.vol.data()),
          p_rho2(P.p_rho2.data()),
          eta(P.eta.data()),
          nx(P.nx.data()),
          ny(P.ny.data()),
          nz(P.nz.data()),
          depth(P.depth.data()),
          repels(repels),
          m(P.mass),
          alpha(st.artificial_viscosity_alpha),
          c0(st.c0_m_s),
          eta_b(st.eta_b_Pa_s),
          d_r(st.repulsion_D_m_s2),
          l0(st.repulsion_l0_m > 0.0 ? st.repulsion_l0_m : st.dx_m),
          eps2(0.01 * K.h * K.h) {}

    // The fields of fluid particle i the pair law reads, loaded once for all its pairs.
    struct Own {
      double vx, vy, vz, p_rho2, rho, eta, vol;
    };
    Own own(std::uint32_t i) const {
      return {vx[i], vy[i], vz[i], p_rho2[i], rho[i], EffectsT::strain_rate ? eta[i] : eta_b,
              vol[i]};
    }

    // No-slip factor (laws.hpp) of fluid particle i and boundary particle j, x_ij = (dx, dy, dz).
    double wall_factor(std::uint32_t j, double dx, double dy, double dz) const {
      return no_slip_factor(dx * nx[j] + dy * ny[j] + dz * nz[j] - depth[j], depth[j]);
    }

    // One pair's terms: the acceleration (m/s^2) of fluid particle i due to j, and
    // c = v_ij . grad_i W_ij (1/(m^3 s)), the continuity term of either particle over the other's
    // volume (eq. 15). For a fluid j the acceleration of j due to i is exactly the negative.
    struct Term {
      double ax, ay, az, c;
      double kv;  // the viscous pair coefficient: its acceleration is kv v_ij (kv <= 0), 1/s
    };

    // The terms of fluid particle i (fields o) and particle j (a boundary particle when Wall),
    // x_ij = (dx, dy, dz), 0 < r2 < support^2. Written without branches, so that the passes can
    // evaluate a buffer of pairs in SIMD lanes. Viscous: the acceleration includes the viscous
    // term kv v_ij (the implicit step's momentum pass leaves it to the solve, which takes kv).
    template <bool Wall, bool Viscous = true>
    Term term(const Own& o, std::uint32_t j, double dx, double dy, double dz, double r2) const {
      const double rij = std::sqrt(r2);
      const double f = K.grad_factor(rij);  // grad_i W_ij = f x_ij
      // a boundary particle is at rest (checked when the solver is built): its velocity is not read
      const double dvx = Wall ? o.vx : o.vx - vx[j], dvy = Wall ? o.vy : o.vy - vy[j],
                   dvz = Wall ? o.vz : o.vz - vz[j];
      const double vdx = dvx * dx + dvy * dy + dvz * dz;
      // isotropic part of sigma_i / rho_i^2 + sigma_j / rho_j^2 (eq. 17)
      double iso = -(o.p_rho2 + p_rho2[j]);
      if constexpr (EffectsT::artificial_viscosity)
        iso -= artificial_viscosity(alpha, c0, K.h, vdx, r2, 0.5 * (o.rho + rho[j]));
      const double mf = m * f;
      double kx = mf * iso;  // the acceleration is kx x_ij + kv v_ij
      double kv = 0.0;
      if constexpr (EffectsT::viscous) {
        // div(2 eta e_dot) / rho by the Morris et al. (1997) pair operator with twice the pair
        // viscosity, 2 eta_b or, where it varies, twice the harmonic mean 4 eta_i eta_j /
        // (eta_i + eta_j) (Cleary & Monaghan 1999; a wall pair takes the fluid's) and, for
        // walls, the no-slip factor: dissipative for every pair (docs/theory.md §2).
        double eta_sum = 2.0 * eta_b;
        if constexpr (EffectsT::strain_rate) {
          if constexpr (Wall) {
            eta_sum = 2.0 * o.eta;
          } else {
            // (0 where both are 0: an eddy viscosity alone at rest)
            eta_sum =
                4.0 * o.eta * eta[j] / std::max(o.eta + eta[j], std::numeric_limits<double>::min());
          }
        }
        kv = mf * eta_sum * r2 / (o.rho * rho[j] * (r2 + eps2));
        if constexpr (Wall) kv *= wall_factor(j, dx, dy, dz);
      }
      if constexpr (EffectsT::repulsion && Wall) kx += repels[j] * repulsion_factor(d_r, l0, rij);
      if constexpr (!Viscous) return {kx * dx, kx * dy, kx * dz, f * vdx, kv};
      return {kx * dx + kv * dvx, kx * dy + kv * dvy, kx * dz + kv * dvz, f * vdx, kv};
    }

    // The terms of fluid particle i (fields o) and each neighbour of a chunk, into buffers: a
    // loop without branches or stores the law reads, which the compiler runs in SIMD lanes.
    // The buffers also carry the continuity terms of i and of j, c V_j and c V_i.
    struct Terms {
      double ax[detail::Near::capacity], ay[detail::Near::capacity], az[detail::Near::capacity],
          ci[detail::Near::capacity], cj[detail::Near::capacity];
      double
          kv[EffectsT::implicit ? detail::Near::capacity : 1];  // the implicit step's coefficients
    };
    // The loop is a function apart: its restrict-qualified parameters tell the compiler that the
    // buffers alias nothing else, and the law comes by value.
    template <bool Wall>
    [[gnu::noinline]] static void terms(const PairLaw law, const Own o, const detail::Near& nb,
                                        std::uint32_t m, Terms& __restrict out) {
      for (std::uint32_t k = 0; k < m; ++k) {
        const std::uint32_t j = nb.j[k];
        const Term t = law.template term<Wall, !EffectsT::implicit>(o, j, nb.dx[k], nb.dy[k],
                                                                    nb.dz[k], nb.r2(k));
        out.ax[k] = t.ax, out.ay[k] = t.ay, out.az[k] = t.az;
        out.ci[k] = law.vol[j] * t.c, out.cj[k] = o.vol * t.c;
        if constexpr (EffectsT::implicit) out.kv[k] = t.kv;
      }
    }

    // Kept by value, with the fields as plain pointers: a pass's own buffers cannot alias them.
    const Kernel<Shape> K;
    const double *vx, *vy, *vz, *rho, *vol, *p_rho2, *eta, *nx, *ny, *nz, *depth;
    const float* repels;  // 1 for a boundary particle of a repulsive group, else 0
    double m, alpha, c0, eta_b, d_r, l0, eps2;
  };

  // Calls f(i) for the live boundary particles (Solver::Impl::live_walls; all of them while
  // all_walls_live), shared among the threads of the enclosing parallel region, with the loop's
  // closing barrier. A per-particle loop gives the same results on any partition.
  template <class F>
  static void for_each_live_wall(const Solver::Impl& im, std::size_t wall_begin, std::size_t n,
                                 F&& f) {
    if (im.all_walls_live) {
#pragma omp for schedule(static)
      for (std::size_t i = wall_begin; i < n; ++i) f(i);
    } else {
      const std::vector<NeighbourList::Run>& runs = im.live_walls;
#pragma omp for schedule(static)
      for (std::size_t r = 0; r < runs.size(); ++r)
        for (std::size_t i = runs[r].begin; i < runs[r].end; ++i) f(i);
    }
  }

  static void step(Solver& s) {
    ParticleStore& P = s.store_;
    const SolverSettings& st = s.settings_;
    const Kernel<Shape> K(s.h_);
    const std::size_t n = P.size(), nf = P.fluid_count;
    const double rho0 = st.rho0_kg_m3;

    // 1. neighbour lists: re-sort the fluid by cell and rebuild once a particle has moved half
    // the skin (the walls were sorted once)
    double t0 = omp_get_wtime();
    Solver::Impl& im = *s.impl_;
    const double skin = im.list_radius_m - K.support;
    if (im.keep_listed) rebuild_lists(s, im.list_radius_m);  // a loaded checkpoint's own lists
    if (im.rebuild || im.max_move2 > 0.25 * skin * skin) rebuild_lists(s, im.list_radius_m);
    const CellGrid& wg = s.wall_grid_;
    const NeighbourList& list = im.list;
    double t1 = omp_get_wtime();
    s.times_.sort_s += t1 - t0;

    // 2. Shepard density re-initialisation (eq. 18), fluid and boundary particles
    if (st.shepard_interval > 0 && s.steps_ > 0 && s.steps_ % st.shepard_interval == 0) {
      shepard_pass(P, im, s.fluid_grid_, wg, K, st);
    }
    double t2 = omp_get_wtime();
    s.times_.shepard_s += t2 - t1;

    // 3. equation of state (eq. 5) and per-particle factors of the pair sums, of the fluid (the
    // excluded fluid included, which keeps its last); a boundary particle's are set wherever its
    // density changes (integrate, shepard_pass), and here in a step where every wall is live
    const TaitEos eos(rho0, st.c0_m_s);
    const std::size_t eos_end = im.all_walls_live ? n : P.wall_begin;
#pragma omp parallel
    detail::for_each_part(
        eos_end, [&](std::size_t i) { detail::set_pressure(P, eos, i); },
        std::array<double*, 3>{P.p.data(), P.p_rho2.data(), P.vol.data()});
    double t3 = omp_get_wtime();
    s.times_.eos_s += t3 - t2;

    // 4. strain rate and effective viscosity (eqs. 1-6); a Newtonian run needs no such pass
    const PairLaw law(P, st, K, im.repels.data());
    double eta_max = EffectsT::viscous ? st.eta_b_Pa_s : 0.0;
    if constexpr (EffectsT::strain_rate)
      eta_max = strain_rate_pass(P, list, im.strain_rate_balance, law, K, st, im.acc);
    double t4 = omp_get_wtime();
    if constexpr (EffectsT::strain_rate)
      s.times_.rates_s += t4 - t3;  // compiled out without the pass

    // 5. continuity (15) and momentum (17)
    forces_pass(P, im, law, K, st);
    if (s.probe_requested_) {
      probe_pass(s, law, K);
      s.probe_requested_ = false;
    }
    double t5 = omp_get_wtime();  // the solve's time is moved out of the integration's below
    s.times_.forces_s += t5 - t4;

    // 6. time step (Monaghan 1992; Morris et al. 1997), from the fluid's largest speed and
    // acceleration and the largest effective viscosity
    double v2max = 0.0, a2max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : v2max, a2max)
    for (std::size_t i = 0; i < nf; ++i) {
      v2max = std::max(v2max, P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
      a2max = std::max(a2max, P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i] + P.az[i] * P.az[i]);
    }
    double dt;
    if (st.fixed_dt_s > 0.0) {
      dt = st.fixed_dt_s;
      s.dt_limit_ = DtLimit::fixed;
    } else {
      const TimeStepLimits limits(st);
      dt = limits.acoustic_s(std::sqrt(v2max));
      s.dt_limit_ = DtLimit::acoustic;
      if (a2max > 0.0) {
        const double dt_f = limits.force_s(std::sqrt(a2max));
        if (dt_f < dt) dt = dt_f, s.dt_limit_ = DtLimit::force;
      }
      if (!EffectsT::implicit && eta_max > 0.0) {
        const double dt_v = limits.viscous_s(eta_max);
        if (dt_v < dt) dt = dt_v, s.dt_limit_ = DtLimit::viscous;
      }
      // A step that collapses (two particles driven into each other, say) would let the run
      // crawl on without end: stop it, naming the particle with the largest acceleration.
      if (dt < st.min_dt_ratio * s.dt_estimate()) {
        std::size_t worst = 0;
        double a2 = -1.0;
        for (std::size_t i = 0; i < nf; ++i) {
          const double q = P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i] + P.az[i] * P.az[i];
          if (q > a2) a2 = q, worst = i;
        }
        s.report_collapsed_step(dt, worst);
      }
    }

    // 7. the implicit viscous step, then the leap-frog kick/drift (eqs. 20-21) with the health
    // check
    if constexpr (EffectsT::implicit) {
      const double t6 = omp_get_wtime();
      viscous_kick(s, dt);
      s.times_.solve_s += omp_get_wtime() - t6;
      t5 += omp_get_wtime() - t6;
    }
    integrate(s, dt);
    im.all_walls_live = false;  // from the next step on, the live walls only
    s.times_.integrate_s += omp_get_wtime() - t5;
  }

  // Kernel weights of a chunk of pairs (SIMD lanes, see PairLaw::terms): W_ij, W_ij / rho_j and
  // the hydrostatic shift h_ij = kappa g . x_ij of the filter (shepard_pass), kappa g = hg.
  struct Weights {
    double w[detail::Near::capacity], w_rho[detail::Near::capacity], h[detail::Near::capacity];
  };
  [[gnu::noinline]] static void weights_loop(const Kernel<Shape> K, const std::array<double, 3> hg,
                                             std::uint32_t m, const detail::Near& __restrict nb,
                                             const double* __restrict rho,
                                             Weights& __restrict out) {
    for (std::uint32_t k = 0; k < m; ++k) {
      out.w[k] = K.w(std::sqrt(nb.r2(k)));
      out.w_rho[k] = out.w[k] / rho[nb.j[k]];
      out.h[k] = hg[0] * nb.dx[k] + hg[1] * nb.dy[k] + hg[2] * nb.dz[k];
    }
  }

  // Shepard filter (eq. 18) of the fluid (over its half lists) and of the boundary particles
  // with fluid within a cell of theirs (over the cells: the filter smooths walls among themselves
  // too, which keeps the inner layers, out of the fluid's reach, in step with the outer ones that
  // carry the wall pressure). [choice] Each neighbour's density enters shifted by the hydrostatic
  // difference to i, rho_j + kappa g . x_ij with kappa = rho0 / c0^2 (the density difference of
  // a fluid at rest, to first order, eq. 5), so that the filter leaves a fluid at rest at rest
  // where the support is cut by the free surface or a wall; the plain eq. 18 pulled the density
  // of a resting layer's surface up and of its bottom down (docs/theory.md §3).
  static void shepard_pass(ParticleStore& P, Solver::Impl& im, const CellGrid& fg,
                           const CellGrid& wg, const Kernel<Shape>& K, const SolverSettings& st) {
    const double rho0 = st.rho0_kg_m3;
    const TaitEos eos(rho0, st.c0_m_s);
    const double kappa = rho0 / (st.c0_m_s * st.c0_m_s);  // kg s^2 / m^5
    const std::array<double, 3> hg{kappa * st.gravity_m_s2[0], kappa * st.gravity_m_s2[1],
                                   kappa * st.gravity_m_s2[2]};
    const NeighbourList& L = im.list;
    TaskBalance& balance = im.shepard_balance;
    Field<double>& filtered = im.scratch;
    Field<double>& acc = im.acc;
    const std::uint32_t nf = static_cast<std::uint32_t>(P.fluid_count);
    const std::uint32_t wall_offset = static_cast<std::uint32_t>(P.wall_begin);
    const std::size_t n = P.size();
    filtered.resize(n);
    acc.resize(2 * std::size_t{nf});
    // sum of W_ij (rho_j + h_ij) / rho_j (m cancels), then of W_ij / rho_j
    double* num = acc.data();
    double* den = acc.data() + nf;
    const double w0 = K.w(0.0);
    const double* rho = P.rho.data();
#pragma omp parallel
    {
#pragma omp single
      balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
#pragma omp for schedule(static)
      for (std::uint32_t i = 0; i < nf; ++i) num[i] = w0, den[i] = w0 / P.rho[i];
      Weights wt;
      detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
        const double inv_rho_i = 1.0 / P.rho[i];
        double num_i = 0.0, den_i = 0.0;
        // j's density at i is rho_j + h_ij, i's at j rho_i - h_ij
        detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                weights_loop(K, hg, m, nb, rho, wt);
                                double nu = num_i, de = den_i;  // in registers
                                for (std::uint32_t k = 0; k < m; ++k) {
                                  const double w = wt.w[k], w_rho = wt.w_rho[k], h = wt.h[k];
                                  nu += w + h * w_rho, de += w_rho;
                                  num[nb.j[k]] += w - h * w * inv_rho_i;
                                  den[nb.j[k]] += w * inv_rho_i;
                                }
                                num_i = nu, den_i = de;
                              });
        detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                weights_loop(K, hg, m, nb, rho, wt);
                                for (std::uint32_t k = 0; k < m; ++k)
                                  num_i += wt.w[k] + wt.h[k] * wt.w_rho[k], den_i += wt.w_rho[k];
                              });
        num[i] += num_i, den[i] += den_i;
      });
#pragma omp for schedule(static) nowait
      for (std::uint32_t i = 0; i < nf; ++i) filtered[i] = num[i] / den[i];
      double wnum = 0.0, wden = 0.0;
      auto add = [&](const detail::Near& nb, std::uint32_t m) {
        weights_loop(K, hg, m, nb, rho, wt);
        for (std::uint32_t k = 0; k < m; ++k)
          wnum += wt.w[k] + wt.h[k] * wt.w_rho[k], wden += wt.w_rho[k];
      };
      NeighbourRange fr[CellGrid::max_ranges], wr[CellGrid::max_ranges];
      // the wall cells, and which have fluid within a cell, as the last list build found them
      const std::vector<std::uint32_t>& cells = im.wall_cells;
      const std::uint8_t* wet = im.wet_cells.data();
#pragma omp for schedule(dynamic, 16)
      for (std::size_t k = 0; k < cells.size(); ++k) {
        const std::uint32_t c = cells[k];
        const std::uint32_t wb = wg.cell_begin(c) + wall_offset, we = wg.cell_end(c) + wall_offset;
        if ((wet[k] & 1u) == 0) {
          // no fluid within a cell, where a wall's density acts on nothing: it stays as it is
          // until fluid comes near (docs/theory.md)
          std::copy(P.rho.begin() + wb, P.rho.begin() + we, filtered.begin() + wb);
          continue;
        }
        const int nfr = fg.neighbour_ranges(c, fr);
        const int nwr = wg.neighbour_ranges(c, wr, wall_offset);
        for (std::uint32_t i = wb; i < we; ++i) {
          wnum = wden = 0.0;  // itself comes with the wall ranges
          detail::for_each_in_ranges(P, P.x[i], P.y[i], P.z[i], fr, nfr, K.support2, add);
          detail::for_each_in_ranges(P, P.x[i], P.y[i], P.z[i], wr, nwr, K.support2, add);
          filtered[i] = wnum / wden;
        }
      }
    }
#pragma omp parallel
    {
#pragma omp for schedule(static) nowait
      for (std::size_t i = 0; i < nf; ++i) {
        P.rho_half[i] += filtered[i] - P.rho[i];
        P.rho[i] = filtered[i];
      }
      // a wall keeps its density at or above rho0 (docs/theory.md); the filter changes only live
      // walls (those with fluid within a cell), and a wall's pressure follows its density
      for_each_live_wall(im, P.wall_begin, n, [&](std::size_t i) {
        const double rho_new = std::max(filtered[i], rho0);
        P.rho_half[i] += rho_new - P.rho[i];
        P.rho[i] = rho_new;
        detail::set_pressure(P, eos, i);
      });
    }
  }

  // The 6 symmetric velocity-gradient terms of a chunk of pairs, t = u x_ij with
  // u = (v_j - v_i) f (grad_i W_ij = f x_ij): xx, yy, zz, xy + yx, xz + zx, yz + zy, which the
  // scatter multiplies by the volume of j for i and, for a fluid j, by that of i for j. A wall's
  // terms carry its volume and the no-slip factor of its mirrored velocity. SIMD lanes, as
  // PairLaw::terms.
  struct StrainRateTerms {
    double t[6][detail::Near::capacity];
    double vol_j[detail::Near::capacity];  // V_j of a fluid j (a wall's is in its t)
    // with a yield stress: W_ij of the wall pairs, for the yield pressure (strain_rate_pass)
    double w[EffectsT::yield ? detail::Near::capacity : 1];
  };
  template <bool Wall>
  [[gnu::noinline]] static void strain_rate_terms(const PairLaw law, const double v_i[3],
                                                  const detail::Near& __restrict nb,
                                                  std::uint32_t m,
                                                  StrainRateTerms& __restrict out) {
    const double vxi = v_i[0], vyi = v_i[1], vzi = v_i[2];
    for (std::uint32_t k = 0; k < m; ++k) {
      const std::uint32_t j = nb.j[k];
      const double dx = nb.dx[k], dy = nb.dy[k], dz = nb.dz[k];
      const double r = std::sqrt(nb.r2(k));
      double f = law.K.grad_factor(r);
      if constexpr (EffectsT::yield && Wall) out.w[k] = law.K.w(r);
      if constexpr (Wall) {
        f *= law.wall_factor(j, dx, dy, dz) * law.vol[j];
      } else {
        out.vol_j[k] = law.vol[j];
      }
      // a boundary particle at rest: 0 - v_i, exactly as with its stored velocity 0
      const double vxj = Wall ? 0.0 : law.vx[j], vyj = Wall ? 0.0 : law.vy[j],
                   vzj = Wall ? 0.0 : law.vz[j];
      const double ux = (vxj - vxi) * f, uy = (vyj - vyi) * f, uz = (vzj - vzi) * f;
      out.t[0][k] = ux * dx, out.t[1][k] = uy * dy, out.t[2][k] = uz * dz;
      out.t[3][k] = ux * dy + uy * dx, out.t[4][k] = ux * dz + uz * dx;
      out.t[5][k] = uy * dz + uz * dy;
    }
  }

  // The sums of the fluid pairs of a chunk, in list order: i's (its lanes l4, l2, see detail::V4)
  // over the neighbours' volumes, and each neighbour's over i's. A function apart, whose
  // restrict-qualified parameters let i's sums stay in registers through the scatter: inlined,
  // they were kept in memory, stored and reloaded for every pair.
  // With a yield stress each particle also keeps, after its six sums, the two sums of its
  // yield pressure (strain_rate_pass), which only its own pass adds to.
  static constexpr std::size_t kStrainRateSums = EffectsT::yield ? 8 : 6;  // values per particle
  [[gnu::noinline]] static void strain_rate_scatter(
      const StrainRateTerms& __restrict t, const detail::Near& __restrict nb, std::uint32_t m,
      double vol_i, double* __restrict sym, detail::V4& __restrict l4, detail::V2& __restrict l2) {
    detail::V4 li4 = l4;
    detail::V2 li2 = l2;
    for (std::uint32_t k = 0; k < m; ++k) {
      const detail::V4 t4 = {t.t[0][k], t.t[1][k], t.t[2][k], t.t[3][k]};
      const detail::V2 t2 = {t.t[4][k], t.t[5][k]};
      li4 += t.vol_j[k] * t4, li2 += t.vol_j[k] * t2;
      double* sj = sym + kStrainRateSums * std::size_t{nb.j[k]};
      detail::V4 s4;
      detail::V2 s2;
      std::memcpy(&s4, sj, sizeof s4), std::memcpy(&s2, sj + 4, sizeof s2);
      s4 += vol_i * t4, s2 += vol_i * t2;
      std::memcpy(sj, &s4, sizeof s4), std::memcpy(sj + 4, &s2, sizeof s2);
    }
    l4 = li4, l2 = li2;
  }

  // Strain rate (eqs. 2-4, SPH gradient of v) and the effective viscosity of every fluid
  // particle: regularised Bingham / Drucker–Prager (eqs. 1, 6, laws.hpp) with a yield stress,
  // plus the Smagorinsky eddy viscosity with the closure; walls enter with their no-slip
  // mirrored velocity. Returns the largest effective viscosity (Pa s).
  //
  // [choice] The yield stress takes the pressure of the particle and of the walls within its
  // support, p_i' = (V_i p_i W_0 + sum_w V_w p_w W_iw) / (V_i W_0 + sum_w V_w W_iw): the own
  // pressure away from walls, and next to a wall the pressure the wall carries. The own pressure
  // of a particle in a layer one or two particles thick is about zero whatever the layer weighs,
  // so such a layer had no friction at its base and ran on down slopes far below its yield angle
  // (docs/theory.md §1).
  static double strain_rate_pass(ParticleStore& P, const NeighbourList& L, TaskBalance& balance,
                                 const PairLaw& pair, const Kernel<Shape>& K,
                                 const SolverSettings& st, Field<double>& acc) {
    const BinghamDruckerPrager law{st.eta_b_Pa_s, st.friction, st.cohesion_Pa, st.papanastasiou_m_s,
                                   st.eta_max_Pa_s};
    const SmagorinskyClosure closure{st.smagorinsky_cs * st.smagorinsky_cs * st.dx_m * st.dx_m};
    const std::uint32_t nf = static_cast<std::uint32_t>(P.fluid_count);
    // L_ab = dv_a / dx_b = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b; only its symmetric part
    // enters the strain rate, so each particle sums the 6 values L_aa and L_ab + L_ba. A fluid
    // pair gives them from u = (v_j - v_i) f and x_ij to both particles, over the other's volume.
    acc.resize(kStrainRateSums * std::size_t{nf});
    double* sym = acc.data();
    const double* p = P.p.data();
    const double w0 = K.w(0.0);
    double eta_max = 0.0;
#pragma omp parallel reduction(max : eta_max)
    {
#pragma omp single
      balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
      detail::for_each_owned<kStrainRateSums>(
          L, balance,
          [&](std::uint32_t i) {
            double* si = sym + kStrainRateSums * std::size_t{i};
            std::fill_n(si, 6, 0.0);
            if constexpr (EffectsT::yield) si[6] = P.vol[i] * p[i] * w0, si[7] = P.vol[i] * w0;
          },
          std::array<double*, 1>{sym});
#pragma omp barrier
      StrainRateTerms t;
      detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
        const double v_i[3] = {P.vx[i], P.vy[i], P.vz[i]};
        const double vol_i = P.vol[i];
        // the 6 sums of i as lanes xx, yy, zz, xy and xz, yz (see detail::V4), and its yield
        // pressure's sums over the walls
        detail::V4 l4 = {};
        detail::V2 l2 = {}, l2p = {};
        detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                strain_rate_terms<false>(pair, v_i, nb, m, t);
                                strain_rate_scatter(t, nb, m, vol_i, sym, l4, l2);
                              });
        detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                strain_rate_terms<true>(pair, v_i, nb, m, t);
                                for (std::uint32_t k = 0; k < m; ++k) {
                                  l4 += detail::V4{t.t[0][k], t.t[1][k], t.t[2][k], t.t[3][k]};
                                  l2 += detail::V2{t.t[4][k], t.t[5][k]};
                                  if constexpr (EffectsT::yield) {
                                    const double vw = pair.vol[nb.j[k]] * t.w[k];
                                    l2p += detail::V2{vw * p[nb.j[k]], vw};
                                  }
                                }
                              });
        double* si = sym + kStrainRateSums * std::size_t{i};
        for (int k = 0; k < 4; ++k) si[k] += l4[k];
        for (int k = 0; k < 2; ++k) si[4 + k] += l2[k];
        if constexpr (EffectsT::yield)
          for (int k = 0; k < 2; ++k) si[6 + k] += l2p[k];
      });
      auto viscosity = [&](std::uint32_t i) {
        const double* g = sym + kStrainRateSums * std::size_t{i};
        // deviatoric strain rate e_dot (eqs. 3-4) and gamma_dot = sqrt(2 e_dot : e_dot) (eq. 2)
        const double tr3 = (g[0] + g[1] + g[2]) / 3.0;
        const double exx = g[0] - tr3, eyy = g[1] - tr3, ezz = g[2] - tr3;
        const double exy = 0.5 * g[3], exz = 0.5 * g[4], eyz = 0.5 * g[5];
        const double e2 =
            exx * exx + eyy * eyy + ezz * ezz + 2.0 * (exy * exy + exz * exz + eyz * eyz);
        const double gamma_dot = std::sqrt(2.0 * e2);
        double eta = st.eta_b_Pa_s;
        if constexpr (EffectsT::yield) eta = law.viscosity(gamma_dot, g[6] / g[7]);
        if constexpr (EffectsT::closure) eta += closure.viscosity(P.rho[i], gamma_dot);
        P.eta[i] = eta;
        eta_max = std::max(eta_max, eta);
      };
      detail::for_each_owned(L, balance, viscosity, std::array<double*, 1>{P.eta.data()});
    }
    return eta_max;
  }

  // Continuity (eq. 15) of fluid and boundary particles and momentum (eq. 17) of the fluid, one
  // evaluation per pair: the fluid neighbour j receives the opposite acceleration and its own
  // continuity term; a boundary particle (dynamic boundary) receives its continuity term only.
  // With the implicit viscous step the momentum leaves out the viscous term and the pass stores
  // its coefficients instead, the matrix of the solve (viscous_solve.hpp): c_ij = -kv_ij in row
  // i for each fluid pair, and the row sums d_i with the walls' pairs.
  static void forces_pass(ParticleStore& P, Solver::Impl& im, const PairLaw& law,
                          const Kernel<Shape>& K, const SolverSettings& st) {
    const NeighbourList& L = im.list;
    TaskBalance& balance = im.forces_balance;
    const double gx = st.gravity_m_s2[0], gy = st.gravity_m_s2[1], gz = st.gravity_m_s2[2];
    const std::size_t n = P.size(), wall_begin = P.wall_begin;
    double* ax = P.ax.data();
    double* ay = P.ay.data();
    double* az = P.az.data();
    double* cont = P.drho.data();  // sum of V_j v_ij . grad_i W_ij, then rho_i times it
    ViscousMatrix& C = im.viscous_matrix;
    if constexpr (EffectsT::implicit) {
      C.col.resize(L.entries()), C.coef.resize(L.entries());
      C.count.resize(P.fluid_count), C.diag.resize(P.fluid_count);
    }
    std::uint32_t* col = C.col.data();
    double* coef = C.coef.data();
    std::uint32_t* count = C.count.data();
    double* diag = C.diag.data();
#pragma omp parallel
    {
#pragma omp single
      balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
      const std::array<double*, 4> sums{ax, ay, az, cont};
      detail::for_each_owned(
          L, balance,
          [&](std::uint32_t i) {
            ax[i] = ay[i] = az[i] = cont[i] = 0.0;
            if constexpr (EffectsT::implicit) diag[i] = 0.0;
          },
          sums);
      // only live walls are listed (the others' sums stay zero)
      for_each_live_wall(im, wall_begin, n, [&](std::size_t i) { cont[i] = 0.0; });
      detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
        const typename PairLaw::Own o = law.own(i);
        double a[3] = {0.0, 0.0, 0.0};
        double cont_i = 0.0;
        double d_i = 0.0;                      // implicit step: the row sum of i
        std::uint32_t row = L.fluid_first(i);  // and where its next entry goes
        // per chunk: the pair terms into buffers (SIMD lanes), then the sums in list order
        typename PairLaw::Terms t;
        detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                PairLaw::template terms<false>(law, o, nb, m, t);
                                // in registers: the scatter cannot alias them
                                double a0 = a[0], a1 = a[1], a2 = a[2], c_i = cont_i;
                                for (std::uint32_t k = 0; k < m; ++k) {
                                  const std::uint32_t j = nb.j[k];
                                  a0 += t.ax[k], a1 += t.ay[k], a2 += t.az[k];
                                  ax[j] -= t.ax[k], ay[j] -= t.ay[k], az[j] -= t.az[k];
                                  c_i += t.ci[k], cont[j] += t.cj[k];
                                }
                                a[0] = a0, a[1] = a1, a[2] = a2, cont_i = c_i;
                                if constexpr (EffectsT::implicit) {
                                  for (std::uint32_t k = 0; k < m; ++k) {
                                    const std::uint32_t j = nb.j[k];
                                    col[row + k] = j, coef[row + k] = -t.kv[k];
                                    d_i -= t.kv[k], diag[j] -= t.kv[k];
                                  }
                                  row += m;
                                }
                              });
        detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                              [&](const detail::Near& nb, std::uint32_t m) {
                                PairLaw::template terms<true>(law, o, nb, m, t);
                                double a0 = a[0], a1 = a[1], a2 = a[2], c_i = cont_i;
                                for (std::uint32_t k = 0; k < m; ++k) {
                                  a0 += t.ax[k], a1 += t.ay[k], a2 += t.az[k];
                                  c_i += t.ci[k], cont[nb.j[k]] += t.cj[k];
                                }
                                a[0] = a0, a[1] = a1, a[2] = a2, cont_i = c_i;
                                if constexpr (EffectsT::implicit)
                                  for (std::uint32_t k = 0; k < m; ++k) d_i -= t.kv[k];
                              });
        ax[i] += a[0], ay[i] += a[1], az[i] += a[2];
        cont[i] += cont_i;
        if constexpr (EffectsT::implicit) {
          diag[i] += d_i;
          count[i] = row - L.fluid_first(i);
        }
      });
      detail::for_each_owned(
          L, balance,
          [&](std::uint32_t i) {
            ax[i] += gx, ay[i] += gy, az[i] += gz;
            cont[i] *= P.rho[i];
          },
          sums);
      for_each_live_wall(im, wall_begin, n, [&](std::size_t i) { cont[i] *= P.rho[i]; });
    }
  }

  // Re-sorts the active fluid by cell and rebuilds the neighbour lists for pairs within
  // radius_m (support + skin). Periodic coordinates are wrapped here only, so that the image
  // shifts of the lists stay right until the next rebuild. After a checkpoint load the lists are
  // rebuilt from the saved build positions, exactly as the saved run had them.
  static void rebuild_lists(Solver& s, double radius_m) {
    ParticleStore& P = s.store_;
    Solver::Impl& im = *s.impl_;
    const std::size_t nf = P.fluid_count;
    if (!im.keep_listed) {
      const Domain& dom = s.fluid_grid_.domain();
      Field<double>* pos[3] = {&P.x, &P.y, &P.z};
      for (int a = 0; a < 3; ++a) {
        if (!dom.periodic[a]) continue;
        const double lo = dom.lo[a], len = dom.length(a);
        double* q = pos[a]->data();
#pragma omp parallel for schedule(static)
        for (std::size_t i = 0; i < nf; ++i) {
          if (q[i] < lo)
            q[i] += len;
          else if (q[i] >= lo + len)
            q[i] -= len;
        }
      }
      std::copy_n(P.x.begin(), nf, im.xb.begin());
      std::copy_n(P.y.begin(), nf, im.yb.begin());
      std::copy_n(P.z.begin(), nf, im.zb.begin());
    }
    s.fluid_grid_.bin(std::span(im.xb).first(nf), std::span(im.yb).first(nf),
                      std::span(im.zb).first(nf));
    const std::span<const std::uint32_t> order = s.fluid_grid_.order();
    P.permute(order, 0, im.scratch);
    for (Field<double>* v : {&im.xb, &im.yb, &im.zb}) {
      im.scratch.resize(nf);
      for (std::size_t k = 0; k < nf; ++k) im.scratch[k] = (*v)[order[k]];
      std::copy_n(im.scratch.begin(), nf, v->begin());
    }
    im.list.build(im.xb, im.yb, im.zb, nf, P.wall_begin, s.fluid_grid_, s.wall_grid_, radius_m);
    mark_live_walls(s);
    if (im.keep_listed) {
      // the saved run's lists restored: the displacement since they were built stays as saved,
      // so that the next rebuild falls on the step it fell on in the saved run
      im.keep_listed = false;
      return;
    }
    im.rebuild = false;
    im.max_move2 = 0.0;
    ++im.rebuilds;
  }

  // Marks the live walls for the lists just built: the boundary particles of the wall cells with
  // fluid within a cell now, or at the build before. Only walls of the first kind are listed
  // (the list radius is no larger than a cell) and filtered by Shepard; the second kind, no
  // longer listed, settle in the first step after this build (their continuity sums are zero, so
  // rho = rho_half). Every other wall is settled, and integrating it would leave it bitwise as it
  // is: the passes skip it. On the flume scene most walls lie under the dry platform.
  static void mark_live_walls(Solver& s) {
    Solver::Impl& im = *s.impl_;
    const CellGrid& fg = s.fluid_grid_;
    const CellGrid& wg = s.wall_grid_;
    // the walls never move: their cells are found once (a scene may have none)
    if (im.wall_cells.empty() && s.store_.wall_begin < s.store_.size()) {
      for (std::uint32_t c = 0; c < wg.cell_count(); ++c)
        if (wg.cell_begin(c) != wg.cell_end(c)) im.wall_cells.push_back(c);
    }
    const std::vector<std::uint32_t>& cells = im.wall_cells;
    im.wet_cells.resize(cells.size(), 0);
    std::uint8_t* wet = im.wet_cells.data();
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t k = 0; k < cells.size(); ++k) {
      NeighbourRange fr[CellGrid::max_ranges];
      const bool now = fg.neighbour_ranges(cells[k], fr) > 0;
      wet[k] = static_cast<std::uint8_t>(((wet[k] & 1u) << 1) | (now ? 1u : 0u));
    }
    // the walls of each cell are contiguous, in cell order: runs of consecutive live cells,
    // cut near a fixed length so that the threads' static shares of the runs are even
    constexpr std::uint32_t run_length = 1024;
    const auto offset = static_cast<std::uint32_t>(s.store_.wall_begin);
    std::vector<NeighbourList::Run>& runs = im.live_walls;
    runs.clear();
    for (std::size_t k = 0; k < cells.size(); ++k) {
      if (wet[k] == 0) continue;
      const std::uint32_t b = wg.cell_begin(cells[k]) + offset, e = wg.cell_end(cells[k]) + offset;
      if (!runs.empty() && runs.back().end == b && runs.back().end - runs.back().begin < run_length)
        runs.back().end = e;
      else
        runs.push_back({b, e});
    }
  }

  // Boundary probes at the start-of-step time: force of the fluid on every particle of each
  // group (eq. 22: minus the sum over fluid i of m_i times the pair acceleration due to it), kept
  // per boundary particle and summed per group, and the Shepard-weighted fluid velocity around
  // the group (eq. 23). Serial gathers in sorted order: deterministic, and cheap because they
  // run only on sampling steps. The group sum adds the pair terms in the same order as the
  // per-particle sums do, not the per-particle sums themselves.
  static void probe_pass(Solver& s, const PairLaw& law, const Kernel<Shape>& K) {
    const ParticleStore& P = s.store_;
    const CellGrid& fg = s.fluid_grid_;
    const CellGrid& wg = s.wall_grid_;
    std::vector<BoundaryProbe>& out = s.probes_;
    out.assign(s.probe_groups_.size(), BoundaryProbe{});
    s.probed_forces_.assign(s.probe_sites_.size(), {0.0, 0.0, 0.0});
    std::vector<double> vel_num(3 * out.size(), 0.0);
    NeighbourRange rg[CellGrid::max_ranges];
    std::uint32_t cell = wg.cell_count();  // the cell whose ranges rg holds
    int nr = 0;
    for (std::size_t k = 0; k < s.probe_sites_.size(); ++k) {
      const Solver::ProbeSite& site = s.probe_sites_[k];
      const std::uint32_t j = site.index;
      if (site.cell != cell) cell = site.cell, nr = fg.neighbour_ranges(cell, rg);
      const std::size_t g = site.slot;
      BoundaryProbe& probe = out[g];
      std::array<double, 3>& on_j = s.probed_forces_[k];
      for (int r = 0; r < nr; ++r) {
        for (std::uint32_t i = rg[r].begin; i < rg[r].end; ++i) {
          // x_ij from boundary j to fluid i; the neighbour shift applies to i here
          const double dx = (P.x[i] + rg[r].sx) - P.x[j], dy = (P.y[i] + rg[r].sy) - P.y[j],
                       dz = (P.z[i] + rg[r].sz) - P.z[j];
          const double r2 = dx * dx + dy * dy + dz * dz;
          if (r2 >= K.support2 || r2 == 0.0) continue;
          const typename PairLaw::Term t = law.template term<true>(law.own(i), j, dx, dy, dz, r2);
          probe.force_N[0] -= P.mass * t.ax;
          probe.force_N[1] -= P.mass * t.ay;
          probe.force_N[2] -= P.mass * t.az;
          on_j[0] -= P.mass * t.ax;
          on_j[1] -= P.mass * t.ay;
          on_j[2] -= P.mass * t.az;
          const double w = P.vol[i] * K.w(std::sqrt(r2));
          vel_num[3 * g] += w * P.vx[i];
          vel_num[3 * g + 1] += w * P.vy[i];
          vel_num[3 * g + 2] += w * P.vz[i];
          probe.fluid_weight += w;
        }
      }
    }
    for (std::size_t g = 0; g < out.size(); ++g) {
      if (out[g].fluid_weight <= 0.0) continue;
      for (int k = 0; k < 3; ++k) out[g].velocity_m_s[k] = vel_num[3 * g + k] / out[g].fluid_weight;
    }
    s.probe_time_s_ = s.time_s_;
  }

  // The backward Euler viscous step (viscous_solve.hpp) over the kick of this step: with the
  // explicit accelerations a (pressure, gravity and the other terms of the momentum pass) the
  // half-step velocity w solves (I + kick C) w = v_half + kick a; a then takes the viscous
  // acceleration (w - v_half - kick a) / kick the solve found, so that the kick of integrate()
  // lands on w and the synchronised velocity (eq. 21) sees the same viscous force.
  static void viscous_kick(Solver& s, double dt) {
    ParticleStore& P = s.store_;
    Solver::Impl& im = *s.impl_;
    const SolverSettings& st = s.settings_;
    const std::size_t nf = P.fluid_count;
    const double kick = 0.5 * (s.dt_s_ + dt);
    for (Field<double>* f : {&im.bx, &im.by, &im.bz, &im.wx, &im.wy, &im.wz}) f->resize(nf);
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      im.bx[i] = P.vhx[i] + kick * P.ax[i];
      im.by[i] = P.vhy[i] + kick * P.ay[i];
      im.bz[i] = P.vhz[i] + kick * P.az[i];
      im.wx[i] = P.vhx[i], im.wy[i] = P.vhy[i], im.wz[i] = P.vhz[i];
    }
    const auto& g = st.gravity_m_s2;
    const double g_abs = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
    const double tolerance = st.implicit_tolerance * (g_abs > 0.0 ? g_abs : 9.81);
    const ViscousSolveResult r =
        solve_viscous(im.list, im.solve_balance, im.viscous_matrix, kick, nf, im.bx.data(),
                      im.by.data(), im.bz.data(), im.wx.data(), im.wy.data(), im.wz.data(),
                      tolerance, st.implicit_max_iterations, im.viscous_work);
    Solver::ViscousStats& stats = s.viscous_stats_;
    stats.last_iterations = r.iterations;
    stats.last_residual_m_s2 = r.residual_m_s2;
    stats.total_iterations += r.iterations;
    stats.max_iterations = std::max(stats.max_iterations, r.iterations);
    ++stats.solves;
    if (!r.converged) s.report_unconverged_solve(r.iterations, r.residual_m_s2, tolerance);
    const double inv_kick = 1.0 / kick;
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      P.ax[i] += (im.wx[i] - im.bx[i]) * inv_kick;
      P.ay[i] += (im.wy[i] - im.by[i]) * inv_kick;
      P.az[i] += (im.wz[i] - im.bz[i]) * inv_kick;
    }
  }

  static void integrate(Solver& s, double dt) {
    ParticleStore& P = s.store_;
    const SolverSettings& st = s.settings_;
    const std::size_t n = P.size();
    const double rho0 = st.rho0_kg_m3;
    const double kick = 0.5 * (s.dt_s_ + dt);  // spacing of the half steps n-1/2 -> n+1/2
    const double half = 0.5 * dt;
    const double max_dev = st.max_density_deviation;
    const TaitEos eos(rho0, st.c0_m_s);
    const Domain& dom = s.fluid_grid_.domain();
    const std::size_t wall_begin = P.wall_begin;
    const double* xb = s.impl_->xb.data();
    const double* yb = s.impl_->yb.data();
    const double* zb = s.impl_->zb.data();
    auto healthy = [&](double rho) {
      return std::isfinite(rho) && std::abs(rho / rho0 - 1.0) <= max_dev;
    };
    std::size_t bad = n;   // lowest index failing the health check
    std::size_t left = 0;  // fluid particles that left the domain in this step
    double move2 = 0.0;    // largest squared displacement since the lists were built
    const Solver::Impl& im = *s.impl_;
#pragma omp parallel reduction(min : bad) reduction(+ : left) reduction(max : move2)
    {
      // the fluid on the threads of the momentum pass just run (its shares)
      const std::array<double*, 11> written{
          P.rho_half.data(), P.rho.data(), P.vhx.data(), P.vhy.data(), P.vhz.data(), P.x.data(),
          P.y.data(),        P.z.data(),   P.vx.data(),  P.vy.data(),  P.vz.data()};
      auto kick_drift = [&](std::uint32_t i) {
        P.rho_half[i] += kick * P.drho[i];
        P.rho[i] = P.rho_half[i] + half * P.drho[i];
        P.vhx[i] += kick * P.ax[i], P.vhy[i] += kick * P.ay[i], P.vhz[i] += kick * P.az[i];
        P.x[i] += dt * P.vhx[i], P.y[i] += dt * P.vhy[i], P.z[i] += dt * P.vhz[i];
        P.vx[i] = P.vhx[i] + half * P.ax[i];
        P.vy[i] = P.vhy[i] + half * P.ay[i];
        P.vz[i] = P.vhz[i] + half * P.az[i];
        const double mx = P.x[i] - xb[i], my = P.y[i] - yb[i], mz = P.z[i] - zb[i];
        move2 = std::max(move2, mx * mx + my * my + mz * mz);
        left += outside(dom, P.x[i], P.y[i], P.z[i]);
        const bool ok = detail::finite_all(P.x[i], P.y[i], P.z[i]) &&
                        detail::finite_all(P.vx[i], P.vy[i], P.vz[i]) && healthy(P.rho[i]);
        if (!ok) bad = std::min<std::size_t>(bad, i);
      };
      detail::for_each_owned(im.list, im.forces_balance, kick_drift, written);
      // boundary particles: only the density evolves (dynamic boundary, docs/theory.md §3), and
      // only that of live walls can; a wall's pressure follows its density
      for_each_live_wall(im, wall_begin, n, [&](std::size_t i) {
        P.rho_half[i] += kick * P.drho[i];
        P.rho[i] = P.rho_half[i] + half * P.drho[i];
        if (P.rho[i] < rho0) {
          // A wall never pulls fluid towards it: its density stays at or above rho0 [choice].
          P.rho_half[i] = std::max(P.rho_half[i], rho0);
          P.rho[i] = rho0;
        }
        if (!healthy(P.rho[i])) bad = std::min(bad, i);
        detail::set_pressure(P, eos, i);
      });
    }
    s.dt_s_ = dt;
    s.time_s_ += dt;
    ++s.steps_;
    s.impl_->max_move2 = move2;
    if (bad < n) s.report_instability(bad);
    if (left > 0) {
      exclude_outflow(P, dom);
      s.impl_->rebuild = true;  // indices moved: the lists are stale
    }
  }

  // A finite position beyond a non-periodic side of the domain.
  static bool outside(const Domain& dom, double x, double y, double z) {
    const double q[3] = {x, y, z};
    for (int a = 0; a < 3; ++a)
      if (!dom.periodic[a] && (q[a] < dom.lo[a] || q[a] > dom.hi[a])) return true;
    return false;
  }

  // Fluid that left the domain (over an open edge, say) takes no further part: it is swapped
  // behind the active fluid and marked excluded, scanning in index order, so the new order does
  // not depend on the threads.
  static void exclude_outflow(ParticleStore& P, const Domain& dom) {
    std::size_t i = 0;
    while (i < P.fluid_count) {
      if (outside(dom, P.x[i], P.y[i], P.z[i])) {
        --P.fluid_count;
        P.swap_particles(i, P.fluid_count);
        P.kind[P.fluid_count] = Kind::excluded;
      } else {
        ++i;
      }
    }
  }
};

// The step for the effect bits (implicit viscosity 32, viscous 16, yield 8, artificial
// viscosity 4, repulsion 2, closure 1); nullptr for a combination that cannot occur.
template <class Shape, int Bits>
constexpr StepFn step_for() {
  constexpr bool iv = Bits & 32, v = Bits & 16, y = Bits & 8, av = Bits & 4, r = Bits & 2,
                 t = Bits & 1;
  if constexpr ((y || t || iv) && !v) {
    return nullptr;  // a yield stress, an eddy viscosity or the implicit step need the viscous term
  } else {
    return &StepKernel<Shape, Effects<v, y, av, r, t, iv>>::step;
  }
}

template <class Shape, int... Bits>
constexpr std::array<StepFn, sizeof...(Bits)> step_table(std::integer_sequence<int, Bits...>) {
  return {step_for<Shape, Bits>()...};
}

// One instantiation of the step per valid effect combination, picked once per run.
template <class Shape>
StepFn pick_step(const EffectSet& e) {
  static constexpr auto table = step_table<Shape>(std::make_integer_sequence<int, 64>{});
  return table[(e.implicit_viscosity << 5) | (e.viscous_stress << 4) | (e.yield_stress << 3) |
               (e.artificial_viscosity << 2) | (e.repulsion << 1) | int(e.turbulence_closure)];
}

}  // namespace pierflow::sph
