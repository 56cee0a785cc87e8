// The particle store's field storage: element i of every field lies at its own cache-line offset
// within a page (so a per-particle loop over many fields does not evict itself from the L1
// cache), and the fields behave as plain arrays when the store is copied, moved and permuted.
#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <set>
#include <type_traits>
#include <vector>

#include "pierflow/sph/particles.hpp"

namespace {

using pierflow::sph::Field;
using pierflow::sph::ParticleStore;

std::vector<const Field<double>*> double_fields(const ParticleStore& P) {
  std::vector<const Field<double>*> out;
  auto collect = [&](const auto& v) {
    if constexpr (std::is_same_v<std::decay_t<decltype(v)>, Field<double>>) out.push_back(&v);
  };
  P.for_each_persistent(collect);
  P.for_each_derived(collect);
  return out;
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

// The field lists drive resizing, re-ordering and exchanging: every field they name follows.
TEST(ParticleStore, EveryListedFieldIsResizedPermutedAndSwapped) {
  ParticleStore P;
  P.resize(4);
  int persistent = 0, derived = 0;
  P.for_each_persistent([&](const auto& v) {
    ++persistent;
    EXPECT_EQ(v.size(), 4u);
  });
  P.for_each_derived([&](const auto& v) {
    ++derived;
    EXPECT_EQ(v.size(), 4u);
  });
  EXPECT_EQ(persistent, 18);  // 15 doubles, kind, group, id
  EXPECT_EQ(derived, 8);
  // each persistent field holds its own values 0..3 shifted by its number; kind is 0 or 1
  int k = 0;
  P.for_each_persistent([&](auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    for (std::size_t i = 0; i < 4; ++i) v[i] = static_cast<T>(k == 15 ? i % 2 : k + i);
    ++k;
  });
  Field<double> scratch;
  const std::vector<std::uint32_t> order = {3, 2, 1, 0};
  P.permute(order, 0, scratch);
  P.swap_particles(0, 1);  // now 2, 3, 1, 0 of the original
  const std::size_t expected[4] = {2, 3, 1, 0};
  k = 0;
  P.for_each_persistent([&](const auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    for (std::size_t i = 0; i < 4; ++i) {
      const std::size_t o = expected[i];
      EXPECT_EQ(v[i], static_cast<T>(k == 15 ? o % 2 : k + o)) << "field " << k << " at " << i;
    }
    ++k;
  });
}

}  // namespace
