#pragma once
// Supports: the constrained nodes (ascending, unique) and, for each, its rows of
// constraints from the scene, applied in row order. Fixed components always hold zero
// velocity; prescribed velocities act while t < until. Constrained nodes are integrated by
// the supports system, not by the integrator, so each node is written by one system only.
#include <cstdint>
#include <vector>

namespace shatter {

struct Supports {
  std::vector<uint32_t> node;                // constrained node, ascending (n_constrained)
  std::vector<uint32_t> row_begin;           // rows of node i: [row_begin[i], row_begin[i+1]) (n_constrained + 1)
  std::vector<uint8_t> fix_x, fix_y;         // 1 = component held at zero velocity (n_rows)
  std::vector<uint8_t> drive_x, drive_y;     // 1 = component driven at vx / vy (n_rows)
  std::vector<double> vx, vy;                // prescribed velocity, m/s (n_rows)
  std::vector<double> until;                 // end of the prescription, s (n_rows)
  std::size_t size() const { return node.size(); }
};

// The constraint's impulse J_n at step n does the work J_n.(v^{n-1/2} + v^{n+1/2})/2; of it,
// the half J_n.v^{n-1/2}/2 belongs before t^n and the rest after, which is the split for
// which E_kin + E_strain - W is exactly conserved by the central-difference scheme (with
// E_kin = m v^{n-1/2}.v^{n+1/2}/2). `work_at_sample` is the work up to t^n on that split.
struct SupportState {
  std::vector<double> external_work;         // work of all impulses so far, J/m (n_constrained)
  std::vector<double> work_at_sample;        // work up to t^n, sample steps, J/m (n_constrained)
};

}  // namespace shatter
