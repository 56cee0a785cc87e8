#pragma once
// The backward Euler viscous step (docs/theory.md §4): the velocity w of the fluid solves
//
//   (I + s C) w = b,   (C w)_i = d_i w_i - sum_j c_ij w_j,
//
// where c_ij = c_ji >= 0 are the coefficients of the Morris et al. (1997) viscous pair operator
// of the fluid pairs, d_i = sum_j c_ij + sum_walls c_iw the row sums with the walls' no-slip
// pairs, and s the kick of the leap-frog. The matrix is symmetric and strictly diagonally
// dominant, so positive definite; the three velocity components share it. It is solved by
// conjugate gradients with the Jacobi preconditioner 1 + s d_i, one solve per component in the
// same passes, warm-started from the previous half-step velocity.
//
// The matrix is stored as the momentum pass leaves it, row i holding the fluid neighbours j > i
// of the half lists, so a product scatters to j in the lists' colour schedule; the dot products
// are summed over fixed blocks of particles in order. The solution is therefore bitwise the same
// for any number of threads.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/task_balance.hpp"

namespace pierflow::sph {

// The matrix C of the fluid [0, nf): row i holds count[i] entries (col, coef) starting at entry
// list.fluid_first(i) (within the entries of its list row, which has room for them).
struct ViscousMatrix {
  Field<std::uint32_t> col;
  Field<double> coef;          // c_ij, 1/s
  Field<std::uint32_t> count;  // entries of row i
  Field<double> diag;          // d_i, 1/s
};

struct ViscousSolveResult {
  int iterations = 0;
  double residual_m_s2 = 0.0;  // max_i |b - (I + s C) w|_i / s at the end
  bool converged = false;
};

// Scratch of the solve, kept between steps to avoid re-allocation.
struct ViscousSolveWork {
  Field<double> w, b, r, z, p, q;  // 3 interleaved components per fluid particle
  std::vector<double> partial;     // per block of particles and component
};

// Solves (I + s C) w = b for the velocity components (vx, vy, vz) of the fluid [0, nf): on entry
// they hold the first guess, on exit the solution; bx, by, bz the right-hand side. Stops once
// the residual over s, in m/s^2, is at most tolerance_m_s2 for every particle and component, or
// after max_iterations. Must be called outside a parallel region.
ViscousSolveResult solve_viscous(const NeighbourList& list, TaskBalance& balance,
                                 const ViscousMatrix& C, double s, std::size_t nf,
                                 const double* bx, const double* by, const double* bz, double* vx,
                                 double* vy, double* vz, double tolerance_m_s2, int max_iterations,
                                 ViscousSolveWork& work);

}  // namespace pierflow::sph
