#include "engine/setup/static_equilibrium.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <spdlog/fmt/fmt.h>

#include <algorithm>
#include <chrono>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "engine/run/schedule.h"
#include "systems/contact_force/potential.h"

namespace shatter {

namespace {

// Rounds of the active set at most (each releases the ties in tension).
constexpr int kMaxRounds = 8;

// Node adjacency: nodes that share a triangle, a joint or a contact pair (each node is its
// own neighbour), as CSR.
struct Adjacency {
  std::vector<uint32_t> offsets, nodes;
};

Adjacency node_adjacency(const Model& M, const State& S) {
  std::vector<uint64_t> keys;
  auto entity = [&](const uint32_t* nd, int n) {
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) keys.push_back(uint64_t(nd[a]) << 32 | nd[b]);
  };
  const auto& T = M.triangles;
  keys.reserve(9 * T.size() + 16 * M.joints.size() + 36 * S.contact.a.size());
  for (std::size_t t = 0; t < T.size(); ++t) {
    const uint32_t nd[3] = {T.n0[t], T.n1[t], T.n2[t]};
    entity(nd, 3);
  }
  const auto& J = M.joints;
  for (std::size_t j = 0; j < J.size(); ++j) {
    if (S.joints.broken[j]) continue;
    const uint32_t nd[4] = {J.i0[j], J.i1[j], J.j0[j], J.j1[j]};
    entity(nd, 4);
  }
  for (std::size_t p = 0; p < S.contact.a.size(); ++p) {
    const uint32_t a = S.contact.a[p], b = S.contact.b[p];
    const uint32_t nd[6] = {T.n0[a], T.n1[a], T.n2[a], T.n0[b], T.n1[b], T.n2[b]};
    entity(nd, 6);
  }
  std::sort(keys.begin(), keys.end());
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  Adjacency adj;
  const std::size_t nn = M.nodes.size();
  adj.offsets.assign(nn + 1, 0);
  adj.nodes.resize(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    ++adj.offsets[(keys[i] >> 32) + 1];
    adj.nodes[i] = static_cast<uint32_t>(keys[i] & 0xffffffffu);
  }
  for (std::size_t k = 0; k < nn; ++k) adj.offsets[k + 1] += adj.offsets[k];
  return adj;
}

// Greedy distance-2 colouring of the free nodes in id order: two nodes of one colour have no
// common neighbour, so a force change at any node comes from at most one of them.
std::vector<std::vector<uint32_t>> colour_free_nodes(const Model& M, const Adjacency& adj) {
  const std::size_t nn = M.nodes.size();
  std::vector<int32_t> colour(nn, -1);
  std::vector<std::size_t> stamp;
  std::vector<std::vector<uint32_t>> groups;
  for (std::size_t k = 0; k < nn; ++k) {
    if (M.nodes.constrained[k]) continue;
    for (uint32_t i = adj.offsets[k]; i < adj.offsets[k + 1]; ++i) {
      const uint32_t m = adj.nodes[i];
      for (uint32_t j = adj.offsets[m]; j < adj.offsets[m + 1]; ++j) {
        const int32_t c = colour[adj.nodes[j]];
        if (c >= 0) stamp[c] = k + 1;
      }
    }
    std::size_t c = 0;
    while (c < stamp.size() && stamp[c] == k + 1) ++c;
    if (c == stamp.size()) {
      stamp.push_back(0);
      groups.emplace_back();
    }
    colour[k] = static_cast<int32_t>(c);
    groups[c].push_back(static_cast<uint32_t>(k));
  }
  return groups;
}

// Contact ties: the pairs that touch at the start (their normal force changes under a
// perturbation of h) are held during the solve by a linear spring, f = f0 - K (u - u0), K the
// stiffness of the penetration side of their force: a kinked force at zero overlap opened by
// one Newton step would leave the next Jacobian without it (and a strip resting on a ply
// without support), so the tie keeps it. After the solve a tie in tension (pulling its
// triangles together, which contact cannot) is released to the plain contact force and the
// solve repeats, until none is: a primal active set.
struct Ties {
  std::vector<uint64_t> key;                // a << 32 | b, sorted (the pair list's order)
  std::vector<std::array<double, 12>> u0;   // the six nodes' coordinates at the start, x y interleaved
  std::vector<std::array<double, 12>> f0;   // their normal contact force at the start
  std::vector<std::array<double, 144>> K;   // -df/du, row-major
  std::vector<uint8_t> held;                // 0 once released
  std::vector<int32_t> of_pair;             // the tie of each pair of the current list, -1 none
};

// The current coordinates of pair k's six nodes (its first triangle's, then its second's).
void pair_coordinates(const Model& M, const State& S, std::size_t k, double px[6], double py[6]) {
  const auto& T = M.triangles;
  const uint32_t a = S.contact.a[k], b = S.contact.b[k];
  const uint32_t n[6] = {T.n0[a], T.n1[a], T.n2[a], T.n0[b], T.n1[b], T.n2[b]};
  for (int i = 0; i < 6; ++i) {
    px[i] = S.nodes.x[n[i]];
    py[i] = S.nodes.y[n[i]];
  }
}

Ties tie_touching_pairs(const Model& M, const State& S, double h) {
  Ties ties;
  for (std::size_t k = 0; k < S.contact.a.size(); ++k) {
    const uint32_t a = S.contact.a[k], b = S.contact.b[k];
    if (!S.triangles.alive[a] || !S.triangles.alive[b]) continue;
    const double pn = M.contact.normal_penalty[S.contact.law[k]];
    double px[6], py[6], f0x[6], f0y[6], fpx[6], fpy[6], fmx[6], fmy[6];
    pair_coordinates(M, S, k, px, py);
    pair_normal_force(px, py, pn, f0x, f0y);
    std::array<double, 144> K{};
    bool touching = false;
    for (int j = 0; j < 12; ++j) {
      double* c = j % 2 == 0 ? &px[j / 2] : &py[j / 2];
      const double c0 = *c;
      *c = c0 + h;
      pair_normal_force(px, py, pn, fpx, fpy);
      *c = c0 - h;
      pair_normal_force(px, py, pn, fmx, fmy);
      *c = c0;
      // The steeper one-sided difference: at a kink, the side that penetrates.
      double np = 0, nm = 0;
      for (int i = 0; i < 6; ++i) {
        np += (fpx[i] - f0x[i]) * (fpx[i] - f0x[i]) + (fpy[i] - f0y[i]) * (fpy[i] - f0y[i]);
        nm += (f0x[i] - fmx[i]) * (f0x[i] - fmx[i]) + (f0y[i] - fmy[i]) * (f0y[i] - fmy[i]);
      }
      const bool plus = np >= nm;
      for (int i = 0; i < 6; ++i) {
        K[(2 * i) * 12 + j] = -(plus ? fpx[i] - f0x[i] : f0x[i] - fmx[i]) / h;
        K[(2 * i + 1) * 12 + j] = -(plus ? fpy[i] - f0y[i] : f0y[i] - fmy[i]) / h;
      }
      touching = touching || np > 0 || nm > 0;
    }
    if (!touching) continue;
    ties.key.push_back(uint64_t(a) << 32 | b);
    std::array<double, 12> u, f;
    for (int i = 0; i < 6; ++i) {
      u[2 * i] = px[i];
      u[2 * i + 1] = py[i];
      f[2 * i] = f0x[i];
      f[2 * i + 1] = f0y[i];
    }
    ties.u0.push_back(u);
    ties.f0.push_back(f);
    ties.K.push_back(K);
  }
  ties.held.assign(ties.key.size(), 1);
  return ties;
}

// After each broadphase: which tie each pair is.
void map_ties(const State& S, Ties& ties) {
  ties.of_pair.assign(S.contact.a.size(), -1);
  for (std::size_t k = 0; k < S.contact.a.size(); ++k) {
    const uint64_t key = uint64_t(S.contact.a[k]) << 32 | S.contact.b[k];
    const auto it = std::lower_bound(ties.key.begin(), ties.key.end(), key);
    if (it != ties.key.end() && *it == key) ties.of_pair[k] = static_cast<int32_t>(it - ties.key.begin());
  }
}

// The held ties' forces, in place of the contact force of their pairs (before the gather).
// Returns, with `tense` set, the number of held ties in tension: the force on the first
// triangle pointing towards the second.
std::size_t apply_ties(const Model& M, State& S, const Ties& ties, std::vector<uint8_t>* tense = nullptr) {
  std::size_t n = 0;
  for (std::size_t k = 0; k < ties.of_pair.size(); ++k) {
    const int32_t t = ties.of_pair[k];
    if (t < 0 || !ties.held[t]) continue;
    double px[6], py[6], du[12], f[12];
    pair_coordinates(M, S, k, px, py);
    for (int i = 0; i < 6; ++i) {
      du[2 * i] = px[i] - ties.u0[t][2 * i];
      du[2 * i + 1] = py[i] - ties.u0[t][2 * i + 1];
    }
    for (int r = 0; r < 12; ++r) {
      double v = ties.f0[t][r];
      for (int j = 0; j < 12; ++j) v -= ties.K[t][r * 12 + j] * du[j];
      f[r] = v;
    }
    for (int i = 0; i < 6; ++i) {
      S.contact.fx[6 * k + i] = f[2 * i];
      S.contact.fy[6 * k + i] = f[2 * i + 1];
    }
    S.contact.quiet[k] = 0;
    if (tense) {
      const double Fx = f[0] + f[2] + f[4], Fy = f[1] + f[3] + f[5];
      const double dx = (px[0] + px[1] + px[2] - px[3] - px[4] - px[5]) / 3, dy = (py[0] + py[1] + py[2] - py[3] - py[4] - py[5]) / 3;
      if (Fx * dx + Fy * dy < 0) {
        (*tense)[t] = 1;
        ++n;
      }
    }
  }
  return n;
}

}  // namespace

void reset_crack_damage(const Model& M, State& S) {
  for (auto* v : {&S.joints.dmax0, &S.joints.dmax1, &S.joints.dmax2})
    std::fill(v->begin() + M.crack_begin, v->begin() + M.crack_end, 0.0);
  // A flawless interior: the onsets of the search's evaluations are forgotten. Its joints stay
  // unreached: only the fracture update reaches them, and neither search runs it.
  std::fill(S.joints.onset.begin(), S.joints.onset.end(), uint8_t{0});
}

namespace {

// One static solve: the free unknowns, the force evaluation through the schedule's systems,
// the residual, the Jacobian by coloured central differences and the damped Newton steps.
class NewtonSolve {
 public:
  NewtonSolve(const Model& M, State& S, const std::vector<uint8_t>& held_bodies, int max_iterations, double tolerance,
              const SetupWatch& watch)
      : M_(M), S_(S), schedule_(M), max_iterations_(max_iterations), tolerance_(tolerance), iface0_(S.iface),
        watch_(watch), progress_(watch) {
    const std::size_t nn = M.nodes.size();
    dof_.assign(nn, -1);
    for (std::size_t k = 0; k < nn; ++k)
      if (!M.nodes.constrained[k] && !(M.nodes.body[k] < held_bodies.size() && held_bodies[M.nodes.body[k]]))
        dof_[k] = static_cast<int64_t>(nfree_++);
    rep.unknowns = 2 * nfree_;
    for (const System* s : schedule_.systems()) {
      if (s->phase == Phase::broadphase) broadphase_.push_back(s);
      if (s->phase == Phase::force) force_.push_back(s);
      if (s->phase == Phase::gather) gather_.push_back(s);
    }
    info_.dt = M.dt;
    r_.resize(static_cast<Eigen::Index>(2 * nfree_));
    // The perturbation: 1e-6 of the smallest element's size (round-off of the force
    // differences is then about 1e-7 of the column, its truncation error below that).
    double amin = std::numeric_limits<double>::infinity();
    for (double a : M.triangles.area0) amin = std::min(amin, a);
    h_ = 1e-6 * std::sqrt(2.0 * amin);
    A_.resize(static_cast<Eigen::Index>(2 * nfree_), static_cast<Eigen::Index>(2 * nfree_));
  }

  bool anything_free() const { return nfree_ > 0; }

  // The ties of the pairs touching at the start, and the first residual; false when it is 0.
  bool start() {
    for (const System* s : broadphase_) s->run(M_, S_, info_, Lanes::widest);
    ties_ = tie_touching_pairs(M_, S_, h_);
    map_ties(S_, ties_);
    rep.ties = ties_.key.size();
    tied_ = true;
    evaluate();
    rep.residual0 = rep.residual = residual();
    if (rep.residual0 == 0) rep.converged = true;
    return rep.residual0 != 0;
  }

  // Rounds: solve with the ties held, release those in tension, again until none is.
  void rounds() {
    std::vector<uint8_t> tense(ties_.key.size(), 0);
    for (;;) {
      const bool reached = newton();  // false: stalled at the kinks of released pairs
      ++rep.rounds;
      if (rep.stopped) break;
      std::fill(tense.begin(), tense.end(), 0);
      evaluate();
      const std::size_t n = apply_ties(M_, S_, ties_, &tense);
      if (n == 0 || rep.rounds == kMaxRounds) {
        rep.converged = reached && n == 0;
        break;
      }
      for (std::size_t t = 0; t < tense.size(); ++t)
        if (tense[t]) ties_.held[t] = 0;
      rep.released += n;
      evaluate();
      rep.residual = residual();
    }
  }

  // Last, the plain contact force: where the pairs held have overlapped by more than the
  // perturbation their force is smooth, and the ties' linearisation at zero overlap (exact
  // for an edge, not for a corner, whose force grows as the overlap squared) gives way to it.
  void finish() {
    tied_ = false;
    evaluate();
    rep.residual_contact = rep.residual = residual();
    if (rep.converged && !rep.stopped) {
      newton();
      rep.residual_contact = rep.residual;
      rep.converged = done();
    }
    evaluate();  // the state's forces are those of the final positions
  }

  StaticReport rep;

 private:
  void evaluate() {
    S_.iface = iface0_;
    for (const System* s : force_) s->run(M_, S_, info_, Lanes::widest);
    if (tied_) apply_ties(M_, S_, ties_);
    for (const System* s : gather_) s->run(M_, S_, info_, Lanes::widest);
    reset_crack_damage(M_, S_);
    ++rep.evaluations;
  }
  void find_pairs() {
    for (const System* s : broadphase_) s->run(M_, S_, info_, Lanes::widest);
    map_ties(S_, ties_);
  }
  // r from the last evaluation; returns its largest nodal magnitude.
  double residual() {
    double worst = 0;
    for (std::size_t k = 0; k < dof_.size(); ++k) {
      if (dof_[k] < 0) continue;
      const double rx = S_.nodes.fx[k] + M_.nodes.mass[k] * M_.gravity_x;
      const double ry = S_.nodes.fy[k] + M_.nodes.mass[k] * M_.gravity_y;
      r_[2 * dof_[k]] = rx;
      r_[2 * dof_[k] + 1] = ry;
      worst = std::max(worst, std::hypot(rx, ry));
    }
    return worst;
  }
  bool done() const { return rep.residual <= std::max(tolerance_ * rep.residual0, rep.round_off); }

  // The Jacobian at the current positions, by central differences over the colours (K = -dr/dx).
  void jacobian() {
    const Adjacency adj = node_adjacency(M_, S_);
    const auto groups = colour_free_nodes(M_, adj);
    rep.colours = static_cast<int>(groups.size());
    stiffness_.clear();
    x_save_ = S_.nodes.x;
    y_save_ = S_.nodes.y;
    for (const auto& g : groups)
      for (int d = 0; d < 2; ++d) {
        std::vector<double>& coord = d == 0 ? S_.nodes.x : S_.nodes.y;
        const std::vector<double>& saved = d == 0 ? x_save_ : y_save_;
        for (uint32_t q : g) coord[q] += h_;
        evaluate();
        fp_x_ = S_.nodes.fx;
        fp_y_ = S_.nodes.fy;
        for (uint32_t q : g) coord[q] = saved[q] - h_;
        evaluate();
        for (uint32_t q : g) coord[q] = saved[q];
        for (uint32_t q : g) {
          const int64_t col = 2 * dof_[q] + d;
          for (uint32_t i = adj.offsets[q]; i < adj.offsets[q + 1]; ++i) {
            const uint32_t m = adj.nodes[i];
            if (dof_[m] < 0) continue;
            const double kx = -(fp_x_[m] - S_.nodes.fx[m]) / (2 * h_), ky = -(fp_y_[m] - S_.nodes.fy[m]) / (2 * h_);
            if (kx != 0) stiffness_.emplace_back(2 * dof_[m], col, kx);
            if (ky != 0) stiffness_.emplace_back(2 * dof_[m] + 1, col, ky);
          }
        }
      }
  }

  // From the first Jacobian: omega_c^2 from the stiffest node (its diagonal over its mass): c
  // starts at 1e-10 of it (a period of 1e5 of the shortest) and never goes below 1e-14 of it
  // (the LU's pivots of a free rigid motion stay well above the round-off of the stiff
  // terms); and the residual's floor, ten times the force a one-ulp change of the largest
  // coordinate makes at the stiffest node: below it the residual is round-off.
  void first_scales() {
    std::vector<double> diag(2 * nfree_, 0.0);
    for (const auto& t : stiffness_)
      if (t.row() == t.col()) diag[t.row()] += t.value();
    double wmax = 0;
    for (std::size_t k = 0; k < dof_.size(); ++k)
      if (dof_[k] >= 0) wmax = std::max(wmax, std::max(diag[2 * dof_[k]], diag[2 * dof_[k] + 1]) / M_.nodes.mass[k]);
    c_ = 1e-10 * wmax;
    c_min_ = 1e-14 * wmax;
    double kmax = 0, xmax = 0;
    for (double d : diag) kmax = std::max(kmax, d);
    for (std::size_t k = 0; k < dof_.size(); ++k) xmax = std::max({xmax, std::abs(S_.nodes.x[k]), std::abs(S_.nodes.y[k])});
    rep.round_off = 10.0 * kmax * xmax * std::numeric_limits<double>::epsilon();
  }

  // Newton steps with this Jacobian until one lowers the residual (c raised after each that
  // does not); true when one did.
  bool step(int& steps) {
    const double before = rep.residual;
    const std::size_t n_stiffness = stiffness_.size();
    for (int attempt = 0; attempt < 4; ++attempt) {
      // The mass term after the stiffness, taken off again after the factorisation.
      for (std::size_t k = 0; k < dof_.size(); ++k)
        if (dof_[k] >= 0) {
          stiffness_.emplace_back(2 * dof_[k], 2 * dof_[k], c_ * M_.nodes.mass[k]);
          stiffness_.emplace_back(2 * dof_[k] + 1, 2 * dof_[k] + 1, c_ * M_.nodes.mass[k]);
        }
      A_.setFromTriplets(stiffness_.begin(), stiffness_.end());
      stiffness_.resize(n_stiffness);
      lu_.compute(A_);
      if (lu_.info() != Eigen::Success) {
        c_ *= 100;
        ++rep.rejected;
        continue;
      }
      const Eigen::VectorXd du = lu_.solve(r_);
      for (std::size_t k = 0; k < dof_.size(); ++k)
        if (dof_[k] >= 0) {
          S_.nodes.x[k] = x_save_[k] + du[2 * dof_[k]];
          S_.nodes.y[k] = y_save_[k] + du[2 * dof_[k] + 1];
        }
      find_pairs();
      evaluate();
      const double after = residual();
      if (after < before) {
        rep.residual = after;
        ++rep.iterations;
        ++steps;
        c_ = std::max(c_min_, 0.1 * c_);
        return true;
      }
      S_.nodes.x = x_save_;
      S_.nodes.y = y_save_;
      find_pairs();
      evaluate();
      residual();
      c_ *= 100;
      ++rep.rejected;
    }
    return false;
  }

  // One Newton solve with the ties as they are; true when it reached the tolerance.
  bool newton() {
    int stalls = 0;
    for (int steps = 0; steps < max_iterations_ && !done();) {
      if (watch_.stopped()) {
        rep.stopped = true;
        break;
      }
      jacobian();
      if (c_ < 0) {
        first_scales();
        if (done()) break;
      }
      const double before = rep.residual;
      if (!step(steps)) break;  // at round-off the residual no longer falls: stop
      if (progress_.due())
        progress_.show(fmt::format("set-up: static solve of the residual stress, round {}, Newton step {}: largest "
                                   "free-node force {:.3g} of its start, {:.0f} s",
                                   rep.rounds + 1, rep.iterations, rep.residual / rep.residual0, progress_.elapsed()));
      stalls = rep.residual > 0.9 * before ? stalls + 1 : 0;
      if (stalls >= 2) break;
    }
    return done();
  }

  const Model& M_;
  State& S_;
  const Schedule schedule_;
  const int max_iterations_;
  const double tolerance_;
  const InterfaceState iface0_;
  const SetupWatch watch_;
  SetupProgress progress_;
  std::vector<int64_t> dof_;
  std::size_t nfree_ = 0;
  std::vector<const System*> broadphase_, force_, gather_;
  StepInfo info_;
  Ties ties_;
  bool tied_ = false;  // the held ties act (off for the final evaluation by the plain contact force)
  Eigen::VectorXd r_;
  double h_ = 0;
  std::vector<double> fp_x_, fp_y_, x_save_, y_save_;
  std::vector<Eigen::Triplet<double>> stiffness_;
  Eigen::SparseMatrix<double> A_;
  Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> lu_;
  double c_ = -1, c_min_ = 0;
};

}  // namespace

StaticReport solve_static_equilibrium(const Model& M, State& S, const std::vector<uint8_t>& held_bodies, int max_iterations,
                                      double tolerance, const SetupWatch& watch) {
  const auto start = std::chrono::steady_clock::now();
  NewtonSolve solve(M, S, held_bodies, max_iterations, tolerance, watch);
  if (!solve.anything_free()) return solve.rep;
  if (solve.start()) {
    solve.rounds();
    solve.finish();
  }
  solve.rep.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return solve.rep;
}

}  // namespace shatter
