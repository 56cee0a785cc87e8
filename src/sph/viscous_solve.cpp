#include "viscous_solve.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "pierflow/sph/traversal.hpp"

namespace pierflow::sph {

namespace {

// Particles per block of the dot products: each block is summed in index order, the blocks'
// sums in block order, so the result does not depend on how the threads share the blocks.
constexpr std::size_t kBlock = 1024;

using Vec3 = std::array<double, 3>;

// q = (I + s C) x for the fluid [0, nf), 3 interleaved components; with `z`, x is first made
// the next search direction, x = z + beta x, in the same pass (particle by particle, before its
// row is used). Called by every thread of a parallel region; ends with a barrier.
void multiply(const NeighbourList& list, TaskBalance& balance, const ViscousMatrix& C, double s,
              double* x, double* q, const double* z = nullptr, const Vec3& beta = {}) {
#pragma omp single
  balance.plan(list, static_cast<unsigned>(omp_get_num_threads()));
  const double* d = C.diag.data();
  detail::for_each_owned<3>(
      list, balance,
      [&](std::uint32_t i) {
        const double a = 1.0 + s * d[i];
        for (int c = 0; c < 3; ++c) {
          if (z) x[3 * i + c] = z[3 * i + c] + beta[c] * x[3 * i + c];
          q[3 * i + c] = a * x[3 * i + c];
        }
      },
      std::array<double*, 2>{q, x});
#pragma omp barrier
  const std::uint32_t* col = C.col.data();
  const double* coef = C.coef.data();
  const std::uint32_t* count = C.count.data();
  detail::for_each_coloured(list, balance, [&](std::uint32_t i) {
    const std::uint32_t first = list.fluid_first(i), end = first + count[i];
    const double xi0 = x[3 * i], xi1 = x[3 * i + 1], xi2 = x[3 * i + 2];
    double a0 = 0.0, a1 = 0.0, a2 = 0.0;
    for (std::uint32_t k = first; k < end; ++k) {
      const std::size_t j = 3 * std::size_t{col[k]};
      const double c = s * coef[k];
      a0 += c * x[j], a1 += c * x[j + 1], a2 += c * x[j + 2];
      q[j] -= c * xi0, q[j + 1] -= c * xi1, q[j + 2] -= c * xi2;
    }
    q[3 * i] -= a0, q[3 * i + 1] -= a1, q[3 * i + 2] -= a2;
  });
}

// Per component, a sum (of r.z, p.q) and the largest residual |r|.
struct Reduced {
  Vec3 sum{}, largest{};
};

// Folds f(i, out) over the fluid [0, nf) block by block (out starts at zero for each block), and
// the blocks' values in block order: sums added, largest values by max. Called by every thread
// of a parallel region; ends with a barrier, the result in `total` for all threads.
template <class F>
void reduce(std::size_t nf, std::vector<double>& partial, F&& f, Reduced& total) {
  const std::size_t blocks = (nf + kBlock - 1) / kBlock;
#pragma omp for schedule(static)
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    Reduced acc;
    const std::size_t end = std::min(nf, (blk + 1) * kBlock);
    for (std::size_t i = blk * kBlock; i < end; ++i) f(i, acc);
    for (int c = 0; c < 3; ++c) {
      partial[6 * blk + c] = acc.sum[c];
      partial[6 * blk + 3 + c] = acc.largest[c];
    }
  }
#pragma omp single
  {
    total = Reduced{};
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      for (int c = 0; c < 3; ++c) {
        total.sum[c] += partial[6 * blk + c];
        total.largest[c] = std::max(total.largest[c], partial[6 * blk + 3 + c]);
      }
    }
  }
}

double largest_of(const Vec3& v) { return std::max({v[0], v[1], v[2]}); }

}  // namespace

ViscousSolveResult solve_viscous(const NeighbourList& list, TaskBalance& balance,
                                 const ViscousMatrix& C, double s, std::size_t nf,
                                 const double* bx, const double* by, const double* bz, double* vx,
                                 double* vy, double* vz, double tolerance_m_s2, int max_iterations,
                                 ViscousSolveWork& work) {
  ViscousSolveResult result;
  if (nf == 0) {
    result.converged = true;
    return result;
  }
  for (Field<double>* f : {&work.w, &work.b, &work.r, &work.z, &work.p, &work.q}) f->resize(3 * nf);
  work.partial.resize(6 * ((nf + kBlock - 1) / kBlock));
  double* w = work.w.data();
  double* b = work.b.data();
  double* r = work.r.data();
  double* z = work.z.data();
  double* p = work.p.data();
  double* q = work.q.data();
  const double* d = C.diag.data();
  const double tolerance_m_s = tolerance_m_s2 * s;  // on the residual, a velocity
  // rz: r.z and the largest |r| after the last update; pq: p.q of the last product
  Reduced rz, pq;
  bool done = false;
  // Each iteration is three passes: the new direction p = z + beta p fused with the product
  // q = A p, the sum p.q, and the update of w, r and z fused with r.z and the largest residual.
#pragma omp parallel
  {
    Vec3 beta{};  // each thread's copy, from the shared sums
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) {
      w[3 * i] = vx[i], w[3 * i + 1] = vy[i], w[3 * i + 2] = vz[i];
      b[3 * i] = bx[i], b[3 * i + 1] = by[i], b[3 * i + 2] = bz[i];
    }
    multiply(list, balance, C, s, w, q);
    // r = b - A w, z = r / M, p = z
    reduce(
        nf, work.partial,
        [&](std::size_t i, Reduced& acc) {
          const double inv_m = 1.0 / (1.0 + s * d[i]);
          for (int c = 0; c < 3; ++c) {
            const std::size_t k = 3 * i + c;
            r[k] = b[k] - q[k];
            z[k] = r[k] * inv_m;
            p[k] = z[k];
            acc.sum[c] += r[k] * z[k];
            acc.largest[c] = std::max(acc.largest[c], std::abs(r[k]));
          }
        },
        rz);
#pragma omp single
    done = largest_of(rz.largest) <= tolerance_m_s;
    while (!done) {
      // beta is 0 before the first update, where p already holds z: p = z + 0 p = z
      multiply(list, balance, C, s, p, q, z, beta);
      reduce(
          nf, work.partial,
          [&](std::size_t i, Reduced& acc) {
            for (int c = 0; c < 3; ++c) acc.sum[c] += p[3 * i + c] * q[3 * i + c];
          },
          pq);
      Vec3 alpha;
      for (int c = 0; c < 3; ++c) alpha[c] = pq.sum[c] > 0.0 ? rz.sum[c] / pq.sum[c] : 0.0;
      const Vec3 rz_old = rz.sum;  // read by every thread before the update's single writes rz
      reduce(
          nf, work.partial,
          [&](std::size_t i, Reduced& acc) {
            const double inv_m = 1.0 / (1.0 + s * d[i]);
            for (int c = 0; c < 3; ++c) {
              const std::size_t k = 3 * i + c;
              w[k] += alpha[c] * p[k];
              r[k] -= alpha[c] * q[k];
              z[k] = r[k] * inv_m;
              acc.sum[c] += r[k] * z[k];
              acc.largest[c] = std::max(acc.largest[c], std::abs(r[k]));
            }
          },
          rz);
      for (int c = 0; c < 3; ++c) beta[c] = rz_old[c] > 0.0 ? rz.sum[c] / rz_old[c] : 0.0;
#pragma omp single
      {
        ++result.iterations;
        done = largest_of(rz.largest) <= tolerance_m_s || result.iterations >= max_iterations;
      }
    }
#pragma omp for schedule(static)
    for (std::size_t i = 0; i < nf; ++i) vx[i] = w[3 * i], vy[i] = w[3 * i + 1], vz[i] = w[3 * i + 2];
  }
  result.residual_m_s2 = largest_of(rz.largest) / s;
  result.converged = largest_of(rz.largest) <= tolerance_m_s;
  return result;
}

}  // namespace pierflow::sph
