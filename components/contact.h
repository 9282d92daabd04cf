#pragma once
// Contact: the body pairs that interact, their parameters, and the triangle pairs the
// broadphase found. Pair forces live in per-pair slots (6 nodes: the contactor's three,
// then the target's three), gathered into nodes through a CSR incidence list that is
// rebuilt whenever the pair list changes.
#include <cstdint>
#include <string>
#include <vector>

namespace shatter {

// A probe against every other body (a [[probes]] between = ["A", "*"]).
inline constexpr uint32_t kAnyProbeBody = 0xffffffffu;

// Constant: which bodies touch which, with what law (Model).
struct ContactLaws {
  std::vector<uint32_t> body_a, body_b;       // body pairs, body_a <= body_b (n_body_pairs)
  std::vector<double> normal_penalty;         // p_n, Pa (n_body_pairs)
  std::vector<double> tangential_penalty;     // k_t h, Pa: k_t = this / h of the pair (n_body_pairs)
  std::vector<double> friction;               // Coulomb coefficient mu (n_body_pairs)
  std::vector<int32_t> law_of;                // body pair index of bodies (i, j): law_of[i n_body + j], -1 none
  std::vector<uint8_t> bonded;                // body pair (i n_body + j): 1 = joined by an interface (n_body^2)
  std::vector<uint8_t> capable;               // per triangle: 1 = takes part in contact (n_tri)
  std::vector<uint32_t> tri_joints;           // per triangle its joints, UINT32_MAX none (3 n_tri)
  double buffer = 0;                          // NBS search buffer, m
  double max_diameter = 0;                    // largest bounding-box extent of a capable triangle, m
  bool any = false;
  // Probes: the contact force on body_a from body_b, summed over their pairs.
  std::vector<std::string> probe_name;        // (n_probes)
  std::vector<uint32_t> probe_a, probe_b;     // (n_probes); probe_b kAnyProbeBody: every other body
};

// Changing: the current pair list and everything keyed to it (State).
struct ContactState {
  std::vector<uint32_t> a, b;                 // contactor and target triangle, a < b, sorted (n_pairs)
  std::vector<uint32_t> law;                  // body pair index (n_pairs)
  std::vector<double> fx, fy;                 // slot forces (normal + friction), 6 per pair, N/m (6 n_pairs)
  std::vector<double> ffx, ffy;               // the friction part of them, N/m (6 n_pairs)
  std::vector<double> slip;                   // friction spring extension along the pair tangent, m (n_pairs)
  std::vector<double> normal_work;            // work of the normal forces on this pair so far, J/m (n_pairs)
  std::vector<double> friction_work;          // work of the friction forces so far, J/m (n_pairs)
  std::vector<double> spring_energy;          // friction spring energy now, J/m (n_pairs)
  std::vector<uint8_t> touching;              // 1 = overlapping at the last evaluation (n_pairs)
  // 1 = its last evaluation left every slot, the slip and the spring energy +0 and it was not
  // touching: while its boxes stay apart, or its triangles give no normal force, the pair has
  // nothing to do (n_pairs). Derived, not checkpointed: 0 (evaluate) is always safe, and
  // whatever writes slots outside the contact system sets 0.
  std::vector<uint8_t> quiet;
  std::vector<uint32_t> offsets, slots;       // node -> contact slots CSR (n_nodes + 1, 6 n_pairs)
  std::vector<double> ref_x, ref_y;           // node positions at the last search, m (n_nodes)
  // 1 for a node of an alive contact-capable triangle, else 0 (n_nodes): the travel that
  // triggers a search is measured over these alone, since a node left only by dead triangles
  // (one torn away at hundreds of m/s) can never bring a pair into contact. Derived, not
  // checkpointed: alive only falls, and every death asks for a search, which recomputes it;
  // the broadphase fills it when empty (at the start, after a resume).
  std::vector<double> watch;
  double retired_normal_work = 0;             // work of pairs that left the list, J/m
  double retired_friction_work = 0;
  uint64_t searches = 0;                      // broadphase runs so far
  bool refresh = true;                        // search at the next step (start, or a joint broke)
  std::vector<double> probe_fx, probe_fy;     // probe forces at the last sample, N/m (n_probes)
  // Each probe's largest |F| (N/m, n_probes): over the steps since the last sample on the
  // output's cadence, that sample left out (probe_peak_run), and over those up to the latest
  // sample, it included (probe_peak: the series' probes/NAME/peak). systems/probe_peak.
  std::vector<double> probe_peak_run, probe_peak;
};

}  // namespace shatter
