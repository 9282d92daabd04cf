#include "engine/setup/prestress.h"

#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <limits>

#include "engine/run/schedule.h"
#include "systems/joint_law/crack_law.h"
#include "systems/joint_law/discrete_crack.h"
#include "systems/energy/energy.h"
#include "systems/joint_law/joint_frame.h"

namespace shatter {

double parabola_mean(double z0, double z1, double z2) {
  // The mean of z^2 over a triangle where z is linear: (sum z_i^2 + sum_{i<j} z_i z_j) / 6.
  const double m2 = (z0 * z0 + z1 * z1 + z2 * z2 + z0 * z1 + z1 * z2 + z0 * z2) / 6.0;
  return 1.0 - 3.0 * m2;
}

void assign_prestress(const SceneSpec& spec, Model& M) {
  bool any = false;
  for (const auto& b : spec.bodies) any = any || b.residual_mid_tension > 0;
  if (!any) return;
  const auto& T = M.triangles;
  const auto& N = M.nodes;
  auto& J = M.joints;
  const std::size_t nt = T.size();
  M.triangles.s0xx.assign(nt, 0.0);
  for (std::size_t t = 0; t < nt; ++t) {
    const BodySpec& b = spec.bodies[T.body[t]];
    if (!(b.residual_mid_tension > 0)) continue;
    // The ply: the body's extent in y (a polygon may carry notches within it).
    double y0 = b.shape.min[1], y1 = b.shape.max[1];
    if (b.shape.type == ShapeSpec::Type::polygon) {
      y0 = std::numeric_limits<double>::infinity();
      y1 = -y0;
      for (const Vec2& p : b.shape.points) {
        y0 = std::min(y0, p[1]);
        y1 = std::max(y1, p[1]);
      }
    }
    const double ym = 0.5 * (y0 + y1), th = y1 - y0;
    auto zeta = [&](uint32_t n) { return 2.0 * (N.y0[n] - ym) / th; };
    M.triangles.s0xx[t] = b.residual_mid_tension * parabola_mean(zeta(T.n0[t]), zeta(T.n1[t]), zeta(T.n2[t]));
  }
  J.o0.assign(J.size(), 0.0);
  J.s0.assign(J.size(), 0.0);
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j) {
    const double sxx = 0.5 * (T.s0xx[J.tri_a[j]] + T.s0xx[J.tri_b[j]]);
    if (sxx == 0) continue;
    const uint32_t nd[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
    const joint::Frame F = joint::frame(N.x0.data(), N.y0.data(), nd);
    // Traction on side A (outward normal n): sigma0 . n = sxx nx e_x; normal and shear parts.
    const double sig = sxx * F.nx * F.nx, tau = sxx * F.nx * F.ux;
    const uint32_t body = T.body[J.tri_a[j]];
    // The opening the law's pre-peak branch holds the normal traction at; under compression
    // with the Coulomb term (discrete_crack.h) the shear law is the pressed one, f_s + mu
    // |sigma| with the peak slip scaled with it, taken from that opening as the joint takes it.
    const double o0 = crack::held_opening(sig, J.f_t[j], J.o_p[j]);
    const double mu = M.crack.shear_friction[J.material[j]];
    double fs = J.f_s[j], sp = J.s_p[j];
    if (mu > 0 && o0 < 0) {
      fs = crack::pressed_shear_strength(o0, J.o_p[j], J.f_t[j], J.f_s[j], mu);
      sp = crack::pressed_peak_slip(J.s_p[j], fs, J.f_s[j]);
    }
    if (sig >= J.f_t[j] || std::abs(tau) >= fs)
      throw SceneError(spec.bodies[body].residual_pos, "bodies[" + std::to_string(body) + "].residual_stress",
                       fmt::format("the residual stress ({:.4g} Pa along the ply) exceeds the strength of joint {} "
                                   "(f_t {:.4g} Pa, f_s {:.4g} Pa{}) at rest",
                                   sxx, j, J.f_t[j], J.f_s[j],
                                   fs != J.f_s[j] ? fmt::format(", {:.4g} Pa under its compression", fs) : ""));
    J.o0[j] = o0;
    J.s0[j] = crack::held_slip(tau, fs, sp);
  }
}

namespace {
// Steps the kinetic energy must stay below the tolerance for the relaxation to end without a
// peak: 20,000 steps see every mode of a period up to 80,000 steps reach its amplitude
// (a quarter period), and the static solve has settled the slower ones.
constexpr uint64_t kQuietWindow = 20000;
// An unconverged static solve is still the relaxation's start where it lowered the largest
// free-node force (by the plain contact force) to this fraction of its start: it stalled at
// the kinks of contact that opened, and what is left there the relaxation removes locally
// (the mounted beam at 4 mm: 4e-4 of the start, the relaxation's first kinetic energy peak
// then 2.4e-6 J/m against 0.26 J/m from the unrelaxed state; a ply clamped between rubber
// strips, 1.1e-3: 6.6e-9 J/m against 0.093 J/m).
constexpr double kStaticUseRatio = 1e-2;

// Nothing may be damaged by the field alone at rest: one evaluation at the relaxed state.
void check_undamaged_at_rest(const SceneSpec& spec, const Model& M, State& S, const Schedule& schedule, const StepInfo& info) {
  std::fill(S.nodes.vx.begin(), S.nodes.vx.end(), 0.0);
  std::fill(S.nodes.vy.begin(), S.nodes.vy.end(), 0.0);
  for (const System* s : schedule.systems())
    if (s->phase == Phase::force) s->run(M, S, info, Lanes::widest);
  for (uint32_t j = M.crack_begin; j < M.crack_end; ++j)
    if (S.joints.dmax0[j] > 0 || S.joints.dmax1[j] > 0 || S.joints.dmax2[j] > 0) {
      const uint32_t body = M.triangles.body[M.joints.tri_a[j]];
      const auto& N = M.nodes;
      const auto& J = M.joints;
      throw SceneError(spec.bodies[body].residual_pos, "bodies[" + std::to_string(body) + "].residual_stress",
                       fmt::format("the residual stress alone damages joint {} of body \"{}\" (at x = {:.5g}, y = {:.5g} m) "
                                   "in its equilibrium at rest (lower the field)",
                                   j, M.bodies.name[body], 0.5 * (N.x0[J.i0[j]] + N.x0[J.i1[j]]),
                                   0.5 * (N.y0[J.i0[j]] + N.y0[J.i1[j]])));
    }
}

// The relaxed state is the state at t = 0: at rest, nothing accumulated, the stored energy of
// the field in state.energy0; the scene's initial velocities vx0, vy0 restored.
void start_at_rest(const Model& M, State& S, const Schedule& schedule, StepInfo info, const std::vector<double>& vx0,
                   const std::vector<double>& vy0) {
  std::fill(S.nodes.vx.begin(), S.nodes.vx.end(), 0.0);
  std::fill(S.nodes.vy.begin(), S.nodes.vy.end(), 0.0);
  std::fill(S.triangles.damping_dissipated.begin(), S.triangles.damping_dissipated.end(), 0.0);
  info.sample = true;
  for (const System* s : schedule.systems())
    if (s->phase == Phase::force) s->run(M, S, info, Lanes::widest);
  S.joints.work = S.joints.stored;
  auto& C = S.contact;
  for (auto* v : {&C.slip, &C.normal_work, &C.friction_work, &C.spring_energy, &C.ffx, &C.ffy})
    std::fill(v->begin(), v->end(), 0.0);
  C.retired_normal_work = C.retired_friction_work = 0;
  std::fill(S.slots.fx.begin(), S.slots.fx.end(), 0.0);
  std::fill(S.slots.fy.begin(), S.slots.fy.end(), 0.0);
  std::fill(S.supports.external_work.begin(), S.supports.external_work.end(), 0.0);
  std::fill(S.supports.work_at_sample.begin(), S.supports.work_at_sample.end(), 0.0);
  S.energy0 = deterministic_sum(S.triangles.strain_energy) + deterministic_sum(S.joints.stored);
  S.nodes.vx = vx0;
  S.nodes.vy = vy0;
}

}  // namespace

RelaxReport relax_prestress(World& w, const SceneSpec& spec, uint64_t max_steps, double tolerance, bool static_solve,
                            const SetupWatch& watch) {
  RelaxReport rep;
  Model& M = w.model;
  State& S = w.state;
  if (M.triangles.s0xx.empty()) return rep;
  const std::size_t nn = M.nodes.size();
  const std::vector<double> vx0 = S.nodes.vx, vy0 = S.nodes.vy;
  std::fill(S.nodes.vx.begin(), S.nodes.vx.end(), 0.0);
  std::fill(S.nodes.vy.begin(), S.nodes.vy.end(), 0.0);

  // The field's own elastic energy, sum A0 s0^2 / (2 E): the scale of the tolerance; the area
  // and area-weighted modulus of the prestressed triangles for the stress amplitudes.
  double area = 0, ea = 0;
  for (std::size_t t = 0; t < M.triangles.size(); ++t) {
    const double E = M.materials.young[M.triangles.material[t]];
    if (E <= 0 || M.triangles.s0xx[t] == 0) continue;
    rep.prestress_energy += 0.5 * M.triangles.area0[t] * M.triangles.s0xx[t] * M.triangles.s0xx[t] / E;
    area += M.triangles.area0[t];
    ea += E * M.triangles.area0[t];
  }
  auto amplitude = [&](double energy) { return area > 0 ? std::sqrt(2.0 * (ea / area) * energy / area) : 0.0; };
  // The relaxation's step: the run's phases up to the viscous term, on the current arena's
  // threads (the run's; the same bits on any number, as a run's step).
  const Schedule schedule(M);
  constexpr uint32_t relaxing = Schedule::phase_bit(Phase::broadphase) | Schedule::phase_bit(Phase::force) |
                                Schedule::phase_bit(Phase::gather) | Schedule::phase_bit(Phase::integrate) |
                                Schedule::phase_bit(Phase::viscous);
  StepInfo info = StepInfo::fixed(M.dt);
  auto kinetic = [&] {
    double ke = 0;
    for (std::size_t k = 0; k < nn; ++k)
      ke += 0.5 * M.nodes.mass[k] * (S.nodes.vx[k] * S.nodes.vx[k] + S.nodes.vy[k] * S.nodes.vy[k]);
    return ke;
  };
  // Out-of-balance force: the largest nodal force on a free node (N/m).
  auto imbalance = [&] {
    double f = 0;
    for (std::size_t k = 0; k < nn; ++k)
      if (!M.nodes.constrained[k]) f = std::max(f, std::hypot(S.nodes.fx[k], S.nodes.fy[k]));
    return f;
  };
  double prev = 0, peak = 0, last_peak = std::numeric_limits<double>::infinity(), f_first = -1;
  int quiet_cycles = 0;  // consecutive cycles whose peak is below the tolerance
  uint64_t quiet_steps = 0;  // consecutive steps whose kinetic energy is below it
  // The relaxation's dynamic overshoot is not physical: damage stays reversible while it runs
  // (reset every step), and only the relaxed, static state is checked against the strength.
  // The static solve first: every mode at once, the slowest included; the relaxation then
  // starts next to the equilibrium. Where it stalls (contact pairs released at zero overlap,
  // as between the beam's plies and the rubber strips of its clamps, keep the kink of their
  // force) its state is still used below kStaticUseRatio of the starting imbalance; otherwise
  // the state is restored whole and the relaxation starts from the unrelaxed state.
  if (static_solve) {
    const State start = S;
    // Bodies that start moving (an impactor) are no part of the structure's rest: held where
    // the scene puts them (obstacles, their contact kept) while the structure is solved.
    std::vector<uint8_t> moving(M.bodies.size(), 0);
    for (std::size_t k = 0; k < nn; ++k)
      if (vx0[k] != 0 || vy0[k] != 0) moving[M.nodes.body[k]] = 1;
    rep.newton = solve_static_equilibrium(M, S, moving, 25, 1e-8, watch);
    rep.stopped = rep.newton.stopped;
    if (rep.stopped) return rep;
    rep.newton_used = rep.newton.converged || rep.newton.residual_contact < kStaticUseRatio * rep.newton.residual0;
    if (!rep.newton_used) S = start;
    f_first = rep.newton.residual0;  // the scale of the report's ratio: the imbalance at the start
  }
  SetupProgress progress(watch);
  for (; rep.steps < max_steps; ++rep.steps) {
    // Every 256 steps: the stop request, and the progress line when one is due.
    if (rep.steps % 256 == 0) {
      if (watch.stopped()) {
        rep.stopped = true;
        return rep;
      }
      if (rep.steps > 0 && progress.due())
        progress.show(fmt::format("set-up: relaxing the residual stress, step {} of at most {}: last kinetic energy "
                                  "peak {:.3g} J/m (converged below {:.3g}), {:.0f} s, at most {:.0f} s more",
                                  rep.steps, max_steps, std::isfinite(last_peak) ? last_peak : peak,
                                  tolerance * rep.prestress_energy, progress.elapsed(),
                                  progress.elapsed() * static_cast<double>(max_steps - rep.steps) / rep.steps));
    }
    schedule.step(M, S, info, relaxing);
    reset_crack_damage(M, S);
    if (f_first < 0) f_first = imbalance();  // without the static solve: the first step's forces
    const double ke = kinetic();
    // Quiet for a window: after the static solve the forces left are round-off, and where they
    // have a net part on a body free in space its kinetic energy grows as t^2 without a peak.
    quiet_steps = ke < tolerance * rep.prestress_energy ? quiet_steps + 1 : 0;
    if (quiet_steps >= kQuietWindow) {
      ++rep.steps;
      rep.converged = true;
      last_peak = std::max(peak, ke);
      break;
    }
    if (ke < prev) {
      // Past a kinetic energy peak: restart from rest (kinetic damping).
      last_peak = peak;
      std::fill(S.nodes.vx.begin(), S.nodes.vx.end(), 0.0);
      std::fill(S.nodes.vy.begin(), S.nodes.vy.end(), 0.0);
      prev = peak = 0;
      if (rep.first_peak == 0) rep.first_peak = last_peak;
      // Two quiet cycles in a row: the short cycle after a reset at the peak of a slow mode is
      // quiet too (the fast modes are gone, the slow one restarts from rest), and only the next
      // one shows the slow mode again.
      quiet_cycles = last_peak < tolerance * rep.prestress_energy ? quiet_cycles + 1 : 0;
      if (quiet_cycles >= 2 && rep.steps >= kQuietWindow) {
        rep.converged = true;
        break;
      }
      continue;
    }
    prev = ke;
    peak = std::max(peak, ke);
  }
  rep.kinetic_peak = last_peak;
  rep.residual_stress = amplitude(last_peak);
  rep.field_stress = amplitude(rep.prestress_energy);
  rep.imbalance = f_first > 0 ? imbalance() / f_first : 0.0;  // forces of the last relaxation step

  check_undamaged_at_rest(spec, M, S, schedule, info);
  start_at_rest(M, S, schedule, info, vx0, vy0);
  S.step = 0;
  S.time = 0;
  return rep;
}

std::string relax_summary(const PrestressReport& r) {
  if (r.from_checkpoint)
    return "residual stress: the relaxed state is the checkpoint's (no static solve or relaxation on resume)";
  const std::string ties =
      r.newton_ties > 0 ? fmt::format(", {} contact ties, {} released in tension, {:.3g} by the plain contact force",
                                      r.newton_ties, r.newton_released, r.newton_contact_residual)
                        : std::string();
  const std::string newton =
      r.newton_used
          ? fmt::format("static solve {} in {} Newton steps ({} force evaluations, {:.3g} s; largest free-node force "
                        "{:.3g} of its start{}), then",
                        r.newton_converged ? "converged" : "stalled (used)", r.newton_iterations, r.newton_evaluations,
                        r.newton_seconds, r.newton_residual, ties)
          : fmt::format("static solve did not converge ({} Newton steps, largest free-node force {:.3g} of its start{}, "
                        "{:.3g} s: not used), so",
                        r.newton_iterations, r.newton_residual, ties, r.newton_seconds);
  const std::string peaks =
      r.first_peak > 0 ? fmt::format("kinetic energy peak {:.3g} J/m in the first cycle, {:.3g} J/m in the last: {}",
                                     r.first_peak, r.last_peak, r.converged ? "converged" : "step cap")
                       : fmt::format("kinetic energy below the tolerance throughout, at most {:.3g} J/m: converged",
                                     r.last_peak);
  return fmt::format("residual stress: {} relaxed to equilibrium in {} steps ({}, the remaining motion's stress "
                     "amplitude {:.3g} Pa against the field's rms {:.3g} Pa)",
                     newton, r.steps, peaks, r.residual_stress, r.field_stress);
}

}  // namespace shatter
