#pragma once
// Nodes: the constant part (reference geometry, mass, body) apart from the changing
// part (position, velocity, force). Columns are indexed by a dense node id.
#include <cstdint>
#include <vector>

namespace shatter {

struct NodeModel {
  std::vector<double> x0, y0;      // reference position, m (n_nodes)
  std::vector<double> mass;        // lumped mass per unit thickness, kg/m (n_nodes)
  std::vector<double> inv_mass;    // 1 / mass, m/kg (n_nodes)
  std::vector<uint32_t> body;      // owning body id (n_nodes)
  std::vector<uint8_t> constrained;  // 1 = integrated by the supports system (n_nodes)
  // 1 = a node of a triangle whose damping the viscous_midpoint system takes at the central
  // velocity: that system integrates it, the integrator's node pass leaves it (n_nodes; empty
  // where no material has time.viscous = "midpoint").
  std::vector<uint8_t> midpoint;
  // Subcycling (time.subcycling, engine/core/subcycling.h): the node's velocity is updated every
  // 2^level steps (n_nodes; empty = no subcycling).
  std::vector<uint8_t> level;
  std::size_t size() const { return x0.size(); }
};

struct NodeState {
  std::vector<double> x, y;        // current position x^n, m (n_nodes)
  std::vector<double> vx, vy;      // velocity at the half step v^{n-1/2}, m/s (n_nodes)
  std::vector<double> fx, fy;      // gathered total force at x^n, N/m (n_nodes)
};

// Values at the sample time t^n, filled by the integrator only on sample steps so that
// positions, velocities (mean of the two half steps) and accelerations refer to the
// same instant as the stresses.
struct NodeSample {
  std::vector<double> x, y;        // position x^n, m (n_nodes)
  std::vector<double> vx, vy;      // (v^{n-1/2} + v^{n+1/2}) / 2, m/s (n_nodes)
  std::vector<double> ax, ay;      // (v^{n+1/2} - v^{n-1/2}) / dt, m/s^2 (n_nodes)
  std::vector<double> kinetic;     // m v^{n-1/2}.v^{n+1/2} / 2, J/m (n_nodes)
};

}  // namespace shatter
