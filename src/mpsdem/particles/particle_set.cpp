#include "mpsdem/particles/particle_set.hpp"

#include "mpsdem/core/error.hpp"

namespace mpsdem {

namespace {
template <class T>
void gather(std::vector<T>& a, const std::vector<std::size_t>& order) {
  std::vector<T> out;
  out.reserve(order.size());
  for (std::size_t k : order) out.push_back(a[k]);
  a.swap(out);
}
}  // namespace

template <int D>
void ParticleSet<D>::permute(const std::vector<std::size_t>& order) {
  std::vector<std::int32_t> new_index(size(), -1);
  for (std::size_t k = 0; k < order.size(); ++k) new_index[order[k]] = static_cast<std::int32_t>(k);
  gather(x, order);
  gather(v, order);
  gather(p, order);
  gather(p_solved, order);
  gather(n, order);
  gather(kind, order);
  gather(body, order);
  gather(normal, order);
  gather(mirror, order);
  gather(surface, order);
  gather(dem, order);
  gather(film, order);
  gather(id, order);
  gather(put_back, order);
  for (auto& m : mirror) {
    if (m >= 0) m = new_index[m];
  }
}

template <int D>
std::vector<std::size_t> ParticleSet<D>::compact(const std::vector<std::uint8_t>& keep) {
  std::vector<std::size_t> order;
  std::size_t solids_kept = 0;
  for (std::size_t i = 0; i < size(); ++i) {
    if (!keep[i]) continue;
    if (i < fluid_begin) ++solids_kept;
    order.push_back(i);
  }
  if (solids_kept != fluid_begin) throw Error("ParticleSet::compact: solid particles cannot be removed");
  permute(order);
  return order;
}

template struct ParticleSet<2>;
template struct ParticleSet<3>;

}  // namespace mpsdem
