#include "pierflow/sph/particles.hpp"

#include <algorithm>
#include <atomic>
#include <new>

namespace pierflow::sph {

namespace detail {

namespace {
constexpr std::size_t kPage = 4096, kLine = 64;
std::atomic<unsigned> next_stagger{0};
}  // namespace

// The block starts on a page; the field starts one cache line plus its stagger into it, the line
// before holding the block's address. Successive allocations step 5 lines apart (mod 64 lines),
// which visits all 64 line offsets of a page before repeating one.
void* allocate_staggered(std::size_t bytes) {
  const std::size_t lines = (5 * next_stagger.fetch_add(1, std::memory_order_relaxed)) % 64;
  const std::size_t offset = kLine + lines * kLine;
  auto* block =
      static_cast<unsigned char*>(::operator new (bytes + offset, std::align_val_t{kPage}));
  unsigned char* p = block + offset;
  reinterpret_cast<void**>(p)[-1] = block;
  return p;
}

void deallocate_staggered(void* p) noexcept {
  if (p != nullptr) ::operator delete (static_cast<void**>(p)[-1], std::align_val_t{kPage});
}

}  // namespace detail

std::size_t ParticleSet::count(Kind k) const {
  return static_cast<std::size_t>(std::count(kind.begin(), kind.end(), k));
}

void ParticleSet::add_fluid(double px, double py, double pz, double density) {
  append(px, py, pz, Kind::fluid, 0, density, 0.0, 0.0, 0.0, 0.0);
}

void ParticleSet::add_boundary(double px, double py, double pz, std::uint16_t g, double density,
                               double normal_x, double normal_y, double normal_z, double depth_m) {
  append(px, py, pz, Kind::boundary, g, density, normal_x, normal_y, normal_z, depth_m);
}

void ParticleSet::append(double px, double py, double pz, Kind k, std::uint16_t g, double density,
                         double normal_x, double normal_y, double normal_z, double depth_m) {
  x.push_back(px);
  y.push_back(py);
  z.push_back(pz);
  vx.push_back(0.0);
  vy.push_back(0.0);
  vz.push_back(0.0);
  rho.push_back(density);
  nx.push_back(normal_x);
  ny.push_back(normal_y);
  nz.push_back(normal_z);
  depth.push_back(depth_m);
  kind.push_back(k);
  group.push_back(g);
}

void ParticleStore::resize(std::size_t n) {
  auto assign = [n](auto& v) { v.assign(n, {}); };  // 0, Kind::fluid
  for_each_persistent(assign);
  for_each_derived(assign);
}

namespace {
template <class T>
void apply(Field<T>& v, std::span<const std::uint32_t> order, std::size_t first,
           Field<double>& scratch) {
  scratch.resize(order.size());
  T* base = v.data() + first;
  // kind, group and id fit exactly in a double, so the same scratch serves every field
  for (std::size_t k = 0; k < order.size(); ++k) scratch[k] = static_cast<double>(base[order[k]]);
  for (std::size_t k = 0; k < order.size(); ++k) base[k] = static_cast<T>(scratch[k]);
}
}  // namespace

void ParticleStore::permute(std::span<const std::uint32_t> order, std::size_t first,
                            Field<double>& scratch) {
  for_each_persistent([&](auto& v) { apply(v, order, first, scratch); });
}

void ParticleStore::swap_particles(std::size_t a, std::size_t b) {
  for_each_persistent([&](auto& v) { std::swap(v[a], v[b]); });
  std::swap(eta[a], eta[b]);  // derived, but snapshots taken after the step show it
}

}  // namespace pierflow::sph
