#pragma once
// Triangles (constant-strain, three nodes each). Sorted by material model and then by
// material, so each internal-force system loops over one contiguous range.
#include <cstdint>
#include <vector>

namespace shatter {

struct TriangleModel {
  std::vector<uint32_t> n0, n1, n2;        // node ids, counter-clockwise (n_tri)
  std::vector<uint32_t> material;          // material id (n_tri)
  std::vector<uint32_t> body;              // body id (n_tri)
  std::vector<double> dm00, dm01, dm10, dm11;  // inverse of [X1-X0, X2-X0], 1/m (n_tri)
  std::vector<double> area0;               // reference area, m^2 (n_tri)
  std::vector<double> h;                   // characteristic size sqrt(2 A0), m (n_tri)
  std::vector<double> s0xx;                // initial (residual) stress S0_xx, Pa (n_tri; empty = none)
  std::vector<double> mass_scale;          // inertia over the material's, >= 1 (engine/setup/mass_scaling.h; n_tri; empty = none)
  // The stable step of the triangle's patch over its element bound, in the reference shape
  // (engine/core/patch_step.h; n_tri; empty = the element bounds alone, time.step_bound = "element").
  std::vector<double> step_gain;
  // Subcycling: the force is evaluated every 2^level steps, the lowest level of its nodes
  // (engine/core/subcycling.h; n_tri; empty = no subcycling).
  std::vector<uint8_t> level;
  std::size_t size() const { return n0.size(); }
};

struct TriangleState {
  std::vector<double> sxx, syy, sxy;       // last Cauchy stress (elastic + viscous), Pa (n_tri)
  std::vector<double> strain_energy;       // stored energy at x^n (sample steps), J/m (n_tri)
  std::vector<double> damping_dissipated;  // work done by viscous stress so far, J/m (n_tri)
  std::vector<uint8_t> alive;              // 0 = torn: carries no stress, keeps its mass (n_tri)
  std::vector<uint8_t> tearing;            // 1 = the law reports the tearing criterion this step (n_tri)
  std::vector<double> stretch3;            // thickness stretch (plane-stress Mooney-Rivlin), - (n_tri)
  std::vector<uint8_t> unstable;           // 1 = strong ellipticity lost at the last sample (n_tri)
};

}  // namespace shatter
