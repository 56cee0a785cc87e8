// The particle store's field storage: element i of every field lies at its own cache-line offset
// within a page (so a per-particle loop over many fields does not evict itself from the L1
// cache), and the fields behave as plain arrays when the store is copied, moved and permuted.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <set>
#include <vector>

#include "pierflow/sph/particles.hpp"

namespace {

using pierflow::sph::Field;
using pierflow::sph::ParticleStore;

std::vector<const Field<double>*> double_fields(const ParticleStore& P) {
  return {&P.x,      &P.y,   &P.z,        &P.vx, &P.vy, &P.vz, &P.vhx,   &P.vhy,
          &P.vhz,    &P.rho, &P.rho_half, &P.nx, &P.ny, &P.nz, &P.depth, &P.p,
          &P.p_rho2, &P.vol, &P.eta,      &P.ax, &P.ay, &P.az, &P.drho};
}

std::uintptr_t page_offset(const void* p) {
  return reinterpret_cast<std::uintptr_t>(p) % 4096;
}

// 1e5 particles: 800 KB a field, well past the size from which allocations are whole pages.
TEST(ParticleStore, FieldsOfALargeStoreStartAtDistinctCacheLines) {
  ParticleStore P;
  P.resize(100000);
  std::set<std::uintptr_t> lines;
  for (const Field<double>* f : double_fields(P)) {
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(f->data()) % 64, 0u) << "not on a cache line";
    lines.insert(page_offset(f->data()) / 64);
  }
  EXPECT_EQ(lines.size(), double_fields(P).size()) << "two fields share a cache-line offset";
}

TEST(ParticleStore, CopiesMovesAndPermutesLikePlainArrays) {
  ParticleStore P;
  P.resize(5000);
  std::iota(P.x.begin(), P.x.end(), 0.0);
  std::iota(P.id.begin(), P.id.end(), 0u);
  ParticleStore copy = P;
  EXPECT_EQ(copy.x, P.x);
  EXPECT_NE(copy.x.data(), P.x.data());
  ParticleStore moved = std::move(copy);
  EXPECT_EQ(moved.x, P.x);

  // reverse the last 1000 particles: new[first + k] = old[first + order[k]]
  std::vector<std::uint32_t> order(1000);
  for (std::uint32_t k = 0; k < 1000; ++k) order[k] = 999 - k;
  Field<double> scratch;
  moved.permute(order, 4000, scratch);
  for (std::size_t k = 0; k < 1000; ++k) {
    EXPECT_EQ(moved.x[4000 + k], P.x[4999 - k]);
    EXPECT_EQ(moved.id[4000 + k], P.id[4999 - k]);
  }
  EXPECT_EQ(moved.x[3999], 3999.0);

  // growth re-allocates and keeps the contents
  for (int k = 0; k < 20000; ++k) moved.x.push_back(-1.0);
  EXPECT_EQ(moved.x[4999], P.x[4000]);
  EXPECT_EQ(moved.x.back(), -1.0);
}

}  // namespace
