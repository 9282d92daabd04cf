#pragma once
// Joints: 4-node cohesive elements between two triangles facing each other across an
// edge. Side A is (i0, i1) in the counter-clockwise order of triangle A; side B is
// (j0, j1) with j0 initially at i0 and j1 at i1. The normal points from A into B.
// Sorted by law (one contiguous range per law), then by the Morton key of their midpoint.
#include <cstdint>
#include <vector>

namespace shatter {

enum class SofteningForm : uint8_t { munjiza = 0, as_printed = 1 };

// Discrete crack law parameters per material (meaningful where has_fracture).
struct CrackLaws {
  std::vector<uint8_t> has_fracture;     // material cracks (n_mat)
  std::vector<double> f_t, f_s;          // tensile and shear strength, Pa (n_mat)
  std::vector<double> g1, g2;            // fracture energies G_I, G_II, J/m^2 (n_mat)
  std::vector<double> penalty;           // fracture penalty p, Pa (n_mat)
  std::vector<double> a, b, c;           // softening constants (n_mat)
  std::vector<SofteningForm> form;       // softening function form (n_mat)
  std::vector<uint8_t> energy_exact;     // 1: o_t from G exactly; 0: Y-Geo's o_t = 3 G / f_t (n_mat)
  std::vector<double> pre_peak_share;    // energy exact: the largest share of G worked before the peak (n_mat)
  std::vector<double> shear_friction;    // mu: a point in compression sigma < 0 has the shear strength f_s + mu |sigma| (n_mat)
  std::vector<double> iz;                // integral of z over D in [0, 1] (n_mat)
  // 1: the material's interior is flawless (strength.interior = "flawless"): a joint that draws
  // no surface flaw starts unreached (JointState::unreached) until a crack reaches it (n_mat)
  std::vector<uint8_t> flawless_interior;
};

// Improved Xu-Needleman interface laws, one row per [[interfaces]] (physics.md section 4).
struct InterfaceLaws {
  std::vector<uint32_t> body_a, body_b;   // the two bodies (n_iface)
  std::vector<double> f_t, f_s;           // strengths, Pa
  std::vector<double> g1, g2;             // fracture energies, J/m^2
  std::vector<double> delta_n, delta_s;   // characteristic lengths G_I/(e f_t), G_II/(sqrt(e) f_s), m
  std::vector<double> k_n, k_t;           // initial stiffness G/delta^2, Pa/m
  std::vector<double> k_c;                // compression penalty, Pa/m
  std::vector<double> o_t, s_t;           // ultimate separations 3 G / f, m
  std::vector<double> o_pl, s_pl;         // plastic limits, m
  std::size_t size() const { return f_t.size(); }
};

// Per interface joint (index j - xn_begin), per integration point q (end 0, end 1, midpoint).
struct InterfaceState {
  std::vector<double> kn[3], kt[3];       // history maxima of opening and slip, m
  std::vector<double> pn[3], pt[3];       // plastic offsets (pt signed), m
  std::vector<double> o_prev[3], s_prev[3];  // opening and slip at the last step, m
  std::vector<double> work_normal, work_shear;  // work of separation and of sliding, J/m
  std::vector<double> mode_ratio;         // W_I / W_II at break (NaN before), -
};

inline constexpr uint32_t kNoJoint = 0xffffffffu;

struct JointModel {
  std::vector<uint32_t> i0, i1, j0, j1;  // node ids: side A, side B (n_joint)
  std::vector<uint32_t> tri_a, tri_b;    // the two triangles (n_joint)
  std::vector<uint32_t> material;        // crack-law material id (n_joint)
  std::vector<double> h0;                // reference edge length, m (n_joint)
  // Strength of each joint, Pa (n_joint): its material's tensile_strength and shear_strength,
  // or drawn (engine/setup/strength.h); an interface joint holds its interface's strengths.
  std::vector<double> f_t, f_s;
  // Flaw share of a joint of a material whose strength is drawn: m of surface ("surface") or
  // m^2 of area ("volume"); 0 where the joint draws nothing (n_joint; empty = nothing drawn).
  std::vector<double> flaw_share;
  std::vector<double> penalty;           // fracture penalty p of each crack joint, Pa (crack::extents; n_joint)
  std::vector<double> o_p, s_p;          // peak opening and slip 2 h0 f / p, m (n_joint)
  std::vector<double> o_t, s_t;          // softening extents, m (n_joint)
  std::vector<double> o0, s0;            // initial opening and slip holding a residual stress, m (empty = none)
  // A flawless interior (CrackLaws::flawless_interior; both empty where no material has one):
  // 1 for a crack joint of such a material with no flaw share, which starts unreached (n_joint); and
  // per joint the other crack joints of its two triangles, 4 per joint, kNoJoint where fewer.
  std::vector<uint8_t> flawless;
  std::vector<uint32_t> neighbours;
  // Subcycling: evaluated every 2^level steps, the lowest level of its four nodes
  // (engine/core/subcycling.h; n_joint; empty = no subcycling).
  std::vector<uint8_t> level;
  std::size_t size() const { return i0.size(); }
};

struct JointState {
  std::vector<double> dmax0, dmax1, dmax2;  // largest damage reached at end 0, end 1, midpoint (n_joint)
  std::vector<uint8_t> broken;              // 1 = retired by the fracture update (n_joint)
  std::vector<uint8_t> failing;             // 1 = the law reports failure this step (n_joint)
  std::vector<double> work;                 // work done on the joint so far, J/m (n_joint)
  std::vector<double> stored;               // recoverable energy at x^n (sample steps), J/m (n_joint)
  // A flawless interior (both empty where no material has one): unreached = 1 while no crack has
  // reached the joint: it takes no damage and its tractions go on rising past the peaks
  // (discrete_crack.h); onset = 1 where damage first came to the joint this step, so that the
  // fracture update marks its neighbours reached (unreached = 0) and clears it (n_joint each).
  std::vector<uint8_t> unreached, onset;
  // The discrete crack law's softening factor z(D) of each point, with the damage D it was
  // taken at: {D0, z0, D1, z1, D2, z2} per joint (6 n_joint). A point whose damage has not
  // grown reads its z here instead of an exp and a pow. Derived, not checkpointed: an entry
  // is right for its own D whoever wrote it (the law of a joint never changes), and the
  // builder's D = 0 is never looked up (z = 1 there without the law).
  std::vector<double> softening;
};

}  // namespace shatter
