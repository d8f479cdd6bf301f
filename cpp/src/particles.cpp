#include "sphcore/particles.hpp"

#include <algorithm>

namespace sphcore {

namespace {
template <class T>
void gather(std::vector<T>& field, const std::vector<Index>& order, int width, std::vector<T>& scratch) {
  if (scratch.size() < field.size()) scratch.resize(field.size());
  const Index n = static_cast<Index>(order.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i)
    for (int k = 0; k < width; ++k) scratch[width * i + k] = field[width * order[i] + k];
  // Copy back rather than swap: the field keeps its buffer, so NumPy views stay valid.
  std::copy(scratch.begin(), scratch.begin() + field.size(), field.begin());
}

template <class T>
void compact(std::vector<T>& field, const std::vector<std::uint8_t>& flag, int width) {
  std::size_t w = 0;
  for (std::size_t i = 0; i < flag.size(); ++i) {
    if (flag[i]) continue;
    for (int k = 0; k < width; ++k) field[width * w + k] = field[width * i + k];
    ++w;
  }
  field.resize(width * w);
}
}  // namespace

void Particles::reserve(Index n) {
  for (auto* v : {&pos, &vel, &acc, &wall_vel, &transport_acc}) v->reserve(2 * n);
  for (auto* v : {&rho, &p, &mass, &vol, &shear_switch}) v->reserve(n);
  for (auto* v : {&phase, &kind, &id, &group}) v->reserve(n);
}

Index Particles::append(Index n) {
  const Index first = size();
  const Index total = first + n;
  for (auto* v : {&pos, &vel, &acc, &wall_vel, &transport_acc}) v->resize(2 * total, 0.0);
  for (auto* v : {&rho, &p, &mass, &vol, &shear_switch}) v->resize(total, 0.0);
  phase.resize(total, 0);
  kind.resize(total, 0);
  id.resize(total, 0);
  group.resize(total, 0);
  for (Index i = first; i < total; ++i) id[i] = next_id_++;
  return first;
}

void Particles::remove_flagged(const std::vector<std::uint8_t>& flag) {
  for (auto* v : {&pos, &vel, &acc, &wall_vel, &transport_acc}) compact(*v, flag, 2);
  for (auto* v : {&rho, &p, &mass, &vol, &shear_switch}) compact(*v, flag, 1);
  for (auto* v : {&phase, &kind, &id, &group}) compact(*v, flag, 1);
}

void Particles::permute(const std::vector<Index>& order) {
  for (auto* v : {&pos, &vel, &acc, &wall_vel, &transport_acc}) gather(*v, order, 2, scratch_real_);
  for (auto* v : {&rho, &p, &mass, &vol, &shear_switch}) gather(*v, order, 1, scratch_real_);
  for (auto* v : {&phase, &kind, &id, &group}) gather(*v, order, 1, scratch_int_);
}

std::size_t Particles::bytes_per_particle() const {
  return 5 * 2 * sizeof(Real) + 5 * sizeof(Real) + 4 * sizeof(std::int32_t);
}

}  // namespace sphcore
