#include "engine/setup/mass_scaling.h"

#include <algorithm>
#include <stdexcept>

#include <spdlog/fmt/fmt.h>

#include "engine/core/timestep.h"

namespace shatter {

void sum_node_masses(Model& model) {
  auto& N = model.nodes;
  const auto& T = model.triangles;
  std::fill(N.mass.begin(), N.mass.end(), 0.0);
  for (uint32_t t = 0; t < T.size(); ++t) {
    const double share = inertial_density(model, t) * T.area0[t] / 3.0;
    N.mass[T.n0[t]] += share;
    N.mass[T.n1[t]] += share;
    N.mass[T.n2[t]] += share;
  }
  for (std::size_t k = 0; k < N.size(); ++k) N.inv_mass[k] = 1.0 / N.mass[k];
}

namespace {

// The least factor f >= 1 (to a relative 1e-12, rounded up) with which the triangle's own
// limit, density f rho and joint term extra / f, reaches `step`.
double factor_for(const Model& model, uint32_t t, double extra, double step) {
  const double rho = inertial_density(model, t);
  auto reaches = [&](double f) { return triangle_limit_at(model, t, f * rho, extra / f).dt >= step; };
  double lo = 1.0, hi = 2.0;
  while (!reaches(hi)) {
    lo = hi;
    hi *= 2.0;
    if (hi > 1e12) throw std::runtime_error(fmt::format("mass scaling: triangle {} cannot reach {:.6g} s", t, step));
  }
  while (hi - lo > 1e-12 * hi) {
    const double mid = 0.5 * (lo + hi);
    (reaches(mid) ? hi : lo) = mid;
  }
  return hi;
}

}  // namespace

MassScalingReport scale_mass(Model& model, double stable_step, double max_added_fraction) {
  MassScalingReport r;
  r.stable_step = stable_step;
  auto& T = model.triangles;
  const auto& M = model.materials;
  r.added_by_body.assign(model.bodies.size(), 0.0);
  r.mass_by_body.assign(model.bodies.size(), 0.0);
  for (uint32_t t = 0; t < T.size(); ++t) r.mass_by_body[T.body[t]] += M.density[T.material[t]] * T.area0[t];
  for (double m : r.mass_by_body) r.total_mass += m;
  T.mass_scale.assign(T.size(), 1.0);
  const std::vector<double> rows = stiffness_row_sums(model);
  auto added_of = [&](uint32_t t) { return (T.mass_scale[t] - 1.0) * M.density[T.material[t]] * T.area0[t]; };
  auto added_mass = [&] {
    double a = 0;
    for (uint32_t t = 0; t < T.size(); ++t) a += added_of(t);
    return a;
  };
  for (int round = 1;; ++round) {
    bool changed = false;
    for (uint32_t t = 0; t < T.size(); ++t) {
      const double extra = joint_term(model, rows, t);
      if (triangle_limit_at(model, t, inertial_density(model, t), extra).dt >= stable_step) continue;
      T.mass_scale[t] *= factor_for(model, t, extra, stable_step);
      changed = true;
    }
    if (!changed) break;
    r.rounds = round;
    sum_node_masses(model);
    // The added mass only grows from round to round: stop as soon as it is too much.
    if (added_mass() > max_added_fraction * r.total_mass) {
      r.exceeded = true;
      break;
    }
    if (round == 50) throw std::runtime_error(fmt::format("{:.6g} s not reached in 50 rounds", stable_step));
  }
  for (uint32_t t = 0; t < T.size(); ++t) {
    if (T.mass_scale[t] == 1.0) continue;
    const double added = added_of(t);
    ++r.triangles;
    r.added_mass += added;
    r.added_by_body[T.body[t]] += added;
    r.largest_scale = std::max(r.largest_scale, T.mass_scale[t]);
  }
  if (r.triangles == 0) T.mass_scale.clear();
  return r;
}

std::string mass_scaling_summary(const MassScalingReport& r, const Bodies& bodies) {
  std::string s = fmt::format("mass scaling: stable step {:.6g} s asked; {} triangles given {:.6g} kg/m ({:.4g} % of "
                              "the total mass {:.6g} kg/m), largest factor {:.4g}, {} rounds",
                              r.stable_step, r.triangles, r.added_mass, 100.0 * r.added_mass / r.total_mass,
                              r.total_mass, r.largest_scale, r.rounds);
  for (std::size_t b = 0; b < r.added_by_body.size(); ++b)
    if (r.added_by_body[b] > 0)
      s += fmt::format("; {} +{:.4g} kg/m ({:.3g} % of the body)", bodies.name[b], r.added_by_body[b],
                       100.0 * r.added_by_body[b] / r.mass_by_body[b]);
  return s;
}

}  // namespace shatter
