#pragma once
// Kinematics and force assembly shared by the joint laws (discrete_crack, xu_needleman):
// the joint's current frame, the jumps at its three integration points, the Simpson
// distribution of the point tractions to the four nodes, and the trapezoidal work. Written on
// the number type R (systems/lanes/number.h): double for one joint, a lane vector for W joints
// in discrete_crack's lane kernel (systems/joint_law/crack_lanes.h).
#include <cstdint>

#include "systems/lanes/number.h"

namespace shatter::joint {
namespace {

template <class R>
struct FrameOf {
  R len;           // length of the summed face vectors (twice the mean face length), m
  R ux, uy;        // unit tangent (mean direction of the two faces)
  R nx, ny;        // unit normal, outward of side A (counter-clockwise)
  R px[3], py[3];  // jumps x_B - x_A at end 0, end 1 and the midpoint, m
};

// X, Y: the nodes i0, i1, j0, j1.
template <class R>
inline FrameOf<R> frame_of(const R X[4], const R Y[4]) {
  FrameOf<R> f;
  const R tx = (X[1] - X[0]) + (X[3] - X[2]);
  const R ty = (Y[1] - Y[0]) + (Y[3] - Y[2]);
  f.len = num::root(tx * tx + ty * ty);
  f.ux = tx / f.len;
  f.uy = ty / f.len;
  f.nx = f.uy;
  f.ny = -f.ux;
  const R dx0 = X[2] - X[0], dy0 = Y[2] - Y[0];
  const R dx1 = X[3] - X[1], dy1 = Y[3] - Y[1];
  f.px[0] = dx0;
  f.py[0] = dy0;
  f.px[1] = dx1;
  f.py[1] = dy1;
  f.px[2] = 0.5 * (dx0 + dx1);
  f.py[2] = 0.5 * (dy0 + dy1);
  return f;
}

// Point tractions (t[0..2]) to node forces: side A pulled towards B, side B the reaction;
// the midpoint's share is split equally between the two node pairs.
template <class R>
inline void forces(R h, const R tx[3], const R ty[3], R fx[4], R fy[4]) {
  const R h6 = h / 6.0, h3 = h / 3.0;
  const R f0x = h6 * tx[0] + h3 * tx[2], f0y = h6 * ty[0] + h3 * ty[2];
  const R f1x = h6 * tx[1] + h3 * tx[2], f1y = h6 * ty[1] + h3 * ty[2];
  fx[0] = f0x;
  fy[0] = f0y;
  fx[1] = f1x;
  fy[1] = f1y;
  fx[2] = -f0x;
  fy[2] = -f0y;
  fx[3] = -f1x;
  fy[3] = -f1y;
}

// The work done on the joint over the last step, -dt/2 (f^n + f^{n+1}) . v^{n+1/2} summed
// over its nodes: g the slots' last forces, f the new ones, v the nodes' velocities.
template <class R>
inline R work(const R gx[4], const R gy[4], const R fx[4], const R fy[4], const R vx[4], const R vy[4], double dt) {
  const double hdt = 0.5 * dt;
  R w = num::constant<R>(0.0);
  for (int k = 0; k < 4; ++k) w = w - hdt * ((gx[k] + fx[k]) * vx[k] + (gy[k] + fy[k]) * vy[k]);
  return w;
}

using Frame = FrameOf<double>;

// nd = {i0, i1, j0, j1}.
inline Frame frame(const double* x, const double* y, const uint32_t nd[4]) {
  const double X[4] = {x[nd[0]], x[nd[1]], x[nd[2]], x[nd[3]]};
  const double Y[4] = {y[nd[0]], y[nd[1]], y[nd[2]], y[nd[3]]};
  return frame_of(X, Y);
}

// Simpson weight of point q (ends h/6, midpoint 2h/3).
inline double weight(int q, double h) { return q == 2 ? 2.0 * h / 3.0 : h / 6.0; }

// Stores the new slot forces and returns the work done on the joint over the last step.
inline double commit(double* sfx, double* sfy, uint32_t s0, const uint32_t nd[4], const double fx[4],
                     const double fy[4], const double* vx, const double* vy, double dt) {
  const double v[2][4] = {{vx[nd[0]], vx[nd[1]], vx[nd[2]], vx[nd[3]]}, {vy[nd[0]], vy[nd[1]], vy[nd[2]], vy[nd[3]]}};
  const double w = work(sfx + s0, sfy + s0, fx, fy, v[0], v[1], dt);
  for (int k = 0; k < 4; ++k) {
    sfx[s0 + k] = fx[k];
    sfy[s0 + k] = fy[k];
  }
  return w;
}

}  // namespace
}  // namespace shatter::joint
