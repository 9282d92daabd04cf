#pragma once
// Materials: parameters grouped by model, indexed by material id. Names are resolved at
// scene load; no string lookup happens in a hot loop.
#include <cstdint>
#include <string>
#include <vector>

namespace shatter {

enum class MaterialModel : uint8_t { elastic = 0, mooney_rivlin = 1, rigid = 2 };
enum class Idealisation : uint8_t { plane_stress = 0, plane_strain = 1 };

struct Materials {
  std::vector<std::string> name;           // scene name (n_mat)
  std::vector<MaterialModel> model;        // constitutive model (n_mat)
  std::vector<Idealisation> idealisation;  // 2D assumption (n_mat)
  std::vector<double> density;             // kg/m^3 (n_mat)
  std::vector<double> young;               // Pa (n_mat)
  std::vector<double> poisson;             // - (n_mat)
  std::vector<double> lambda;              // in-plane Lame lambda (plane stress reduced), Pa (n_mat)
  std::vector<double> mu;                  // shear modulus, Pa (n_mat)
  std::vector<double> damping;             // beta of k_s = 2 h beta sqrt(E rho), - (n_mat)
  std::vector<double> viscous_per_h;       // 2 beta sqrt(E rho): k_s = h * this, Pa s/m (n_mat)
  // time.viscous = "midpoint": 1 where the viscous_midpoint system takes the material's damping
  // at the central velocity (its triangles own their nodes); the force phase and the step
  // estimate then take viscous_lagged_per_h = 0 for it, else viscous_per_h (n_mat).
  std::vector<uint8_t> viscous_midpoint;
  std::vector<double> viscous_lagged_per_h;  // Pa s/m (n_mat)
  std::vector<double> failure_stress;      // tearing stress (max principal Cauchy), Pa, 0 = none (n_mat)
  std::vector<double> mu1, mu2, k1;        // Mooney-Rivlin constants, Pa (n_mat; 0 for elastic)
  // Mooney-Rivlin: squared in-plane principal stretches in [elliptic_cmin, elliptic_cmax]
  // are known strongly elliptic (mr::elliptic_bounds, a scan at build); 1, 1 for elastic.
  std::vector<double> elliptic_cmin, elliptic_cmax;  // - (n_mat)
  std::vector<uint32_t> tri_begin, tri_end;  // triangle range of this material (n_mat)
  std::size_t size() const { return name.size(); }
};

}  // namespace shatter
