#include "sphcore/boundary/open_boundaries.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sphcore::boundary {

namespace {
struct Spawn {
  Real x, y, ux, uy, mass, vol, rho, p;
  std::int32_t phase, group;
};

Real along(const Particles& ps, Index i, const Vec2& o, const Vec2& d) {
  return (ps.pos[2 * i] - o.x()) * d.x() + (ps.pos[2 * i + 1] - o.y()) * d.y();
}
}  // namespace

bool update_open_boundaries(Particles& ps, const OpenBoundaryParams& ob, const std::vector<Phase>& phases, Real p_back,
                            MassCounters& mass) {
  mass.in.resize(phases.size(), 0.0);
  mass.out.resize(phases.size(), 0.0);
  mass.lost.resize(phases.size(), 0.0);
  std::int32_t max_group = 0;
  for (const auto& b : ob.inflows) max_group = std::max(max_group, b.group);
  std::vector<int> buffer_of(max_group + 1, -1);
  for (std::size_t k = 0; k < ob.inflows.size(); ++k) buffer_of[ob.inflows[k].group] = static_cast<int>(k);

  constexpr auto fluid = static_cast<std::int32_t>(Kind::Fluid);
  constexpr auto inflow = static_cast<std::int32_t>(Kind::Inflow);
  constexpr auto outflow = static_cast<std::int32_t>(Kind::Outflow);
  const Outlet& out = ob.outlet;
  const Index n = ps.size();
  std::vector<Spawn> spawns;
  std::vector<std::uint8_t> remove;
  bool changed = false;
  // Serial on purpose: the order of spawned particles (hence of every later sum) is then
  // independent of the thread count. The loop is a small part of a list rebuild.
  for (Index i = 0; i < n; ++i) {
    const std::int32_t k = ps.kind[i];
    if (k == inflow) {
      const std::int32_t g = ps.group[i];
      const int b = g <= max_group ? buffer_of[g] : -1;
      if (b < 0) throw std::invalid_argument("inflow particle " + std::to_string(i) + " is in group " + std::to_string(g) +
                                             ", which has no inflow buffer");
      const InflowBuffer& buf = ob.inflows[b];
      if (along(ps, i, buf.origin, buf.direction) <= 0) continue;
      ps.kind[i] = fluid;
      ps.vel[2 * i] = ps.wall_vel[2 * i];
      ps.vel[2 * i + 1] = ps.wall_vel[2 * i + 1];
      mass.in[ps.phase[i]] += ps.mass[i];
      spawns.push_back({ps.pos[2 * i] - buf.length * buf.direction.x(), ps.pos[2 * i + 1] - buf.length * buf.direction.y(),
                        ps.wall_vel[2 * i], ps.wall_vel[2 * i + 1], ps.mass[i], ps.vol[i], ps.rho[i], ps.p[i],
                        ps.phase[i], g});
      changed = true;
    } else if (k == fluid) {
      if (out.enabled && along(ps, i, out.origin, out.direction) > 0) {
        ps.kind[i] = outflow;
        mass.out[ps.phase[i]] += ps.mass[i];
        if (out.characteristic) {
          // Its pressure and velocity come from the fluid beside it at every step
          // (update_walls_adami2012); until then, the normal part of its own velocity.
          const Real un = ps.vel[2 * i] * out.direction.x() + ps.vel[2 * i + 1] * out.direction.y();
          ps.vel[2 * i] = ps.wall_vel[2 * i] = un * out.direction.x();
          ps.vel[2 * i + 1] = ps.wall_vel[2 * i + 1] = un * out.direction.y();
          ps.acc[2 * i] = ps.acc[2 * i + 1] = 0.0;
          changed = true;
          continue;
        }
        // Frozen at its outward component only: a tangential one would carry the particle
        // through the side walls while it crosses the buffer.
        const Real un = std::max(out.min_speed, ps.vel[2 * i] * out.direction.x() + ps.vel[2 * i + 1] * out.direction.y());
        const Real ux = un * out.direction.x(), uy = un * out.direction.y();
        ps.vel[2 * i] = ps.wall_vel[2 * i] = ux;
        ps.vel[2 * i + 1] = ps.wall_vel[2 * i + 1] = uy;
        ps.p[i] = p_back;
        ps.rho[i] = phases[ps.phase[i]].rho0;
        ps.acc[2 * i] = ps.acc[2 * i + 1] = 0.0;
        changed = true;
      } else if (ps.group[i] > 0 && ps.pos[2 * i] > ob.release_x) {
        ps.group[i] = 0;
        changed = true;
      } else if (ps.group[i] == 0 && ps.pos[2 * i] < ob.release_x - ob.return_depth) {
        const Real y = ps.pos[2 * i + 1];
        for (const DuctMouth& m : ob.mouths) {
          if (y >= m.y_lo && y <= m.y_hi) {
            ps.group[i] = m.group;
            changed = true;
            break;
          }
        }
      }
    } else if (k == outflow && out.characteristic && along(ps, i, out.origin, out.direction) < 0) {
      // Back across the outlet plane (the outlet is bidirectional): fluid again.
      ps.kind[i] = fluid;
      mass.out[ps.phase[i]] -= ps.mass[i];
      changed = true;
    } else if (k == outflow && along(ps, i, out.origin, out.direction) > out.length) {
      if (remove.empty()) remove.assign(n, 0);
      remove[i] = 1;
      changed = true;
    }
  }
  if (!remove.empty()) ps.remove_flagged(remove);
  if (!spawns.empty()) {
    const Index first = ps.append(static_cast<Index>(spawns.size()));
    for (std::size_t s = 0; s < spawns.size(); ++s) {
      const Index j = first + static_cast<Index>(s);
      const Spawn& sp = spawns[s];
      ps.pos[2 * j] = sp.x;
      ps.pos[2 * j + 1] = sp.y;
      ps.vel[2 * j] = ps.wall_vel[2 * j] = sp.ux;
      ps.vel[2 * j + 1] = ps.wall_vel[2 * j + 1] = sp.uy;
      ps.mass[j] = sp.mass;
      ps.vol[j] = sp.vol;
      ps.rho[j] = sp.rho;
      ps.p[j] = sp.p;
      ps.phase[j] = sp.phase;
      ps.group[j] = sp.group;
      ps.kind[j] = inflow;
    }
  }
  return changed;
}

}  // namespace sphcore::boundary
