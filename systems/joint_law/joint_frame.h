#pragma once
// Kinematics and force assembly shared by the joint laws (discrete_crack, xu_needleman):
// the joint's current frame, the jumps at its three integration points, the Simpson
// distribution of the point tractions to the four nodes, and the trapezoidal work.
#include <cmath>
#include <cstdint>

namespace shatter::joint {

struct Frame {
  double len;           // length of the summed face vectors (twice the mean face length), m
  double ux, uy;        // unit tangent (mean direction of the two faces)
  double nx, ny;        // unit normal, outward of side A (counter-clockwise)
  double px[3], py[3];  // jumps x_B - x_A at end 0, end 1 and the midpoint, m
};

// nd = {i0, i1, j0, j1}.
inline Frame frame(const double* x, const double* y, const uint32_t nd[4]) {
  Frame f;
  const double tx = (x[nd[1]] - x[nd[0]]) + (x[nd[3]] - x[nd[2]]);
  const double ty = (y[nd[1]] - y[nd[0]]) + (y[nd[3]] - y[nd[2]]);
  f.len = std::sqrt(tx * tx + ty * ty);
  f.ux = tx / f.len;
  f.uy = ty / f.len;
  f.nx = f.uy;
  f.ny = -f.ux;
  const double dx0 = x[nd[2]] - x[nd[0]], dy0 = y[nd[2]] - y[nd[0]];
  const double dx1 = x[nd[3]] - x[nd[1]], dy1 = y[nd[3]] - y[nd[1]];
  f.px[0] = dx0;
  f.py[0] = dy0;
  f.px[1] = dx1;
  f.py[1] = dy1;
  f.px[2] = 0.5 * (dx0 + dx1);
  f.py[2] = 0.5 * (dy0 + dy1);
  return f;
}

// Simpson weight of point q (ends h/6, midpoint 2h/3).
inline double weight(int q, double h) { return q == 2 ? 2.0 * h / 3.0 : h / 6.0; }

// Point tractions (t[0..2]) to node forces: side A pulled towards B, side B the reaction;
// the midpoint's share is split equally between the two node pairs.
inline void forces(double h, const double tx[3], const double ty[3], double fx[4], double fy[4]) {
  const double f0x = h / 6 * tx[0] + h / 3 * tx[2], f0y = h / 6 * ty[0] + h / 3 * ty[2];
  const double f1x = h / 6 * tx[1] + h / 3 * tx[2], f1y = h / 6 * ty[1] + h / 3 * ty[2];
  fx[0] = f0x;
  fy[0] = f0y;
  fx[1] = f1x;
  fy[1] = f1y;
  fx[2] = -f0x;
  fy[2] = -f0y;
  fx[3] = -f1x;
  fy[3] = -f1y;
}

// Stores the new slot forces and returns the work done on the joint over the last step,
// -dt/2 (f^n + f^{n+1}) . v^{n+1/2} summed over its nodes.
inline double commit(double* sfx, double* sfy, uint32_t s0, const uint32_t nd[4], const double fx[4],
                     const double fy[4], const double* vx, const double* vy, double dt) {
  double w = 0;
  for (int k = 0; k < 4; ++k) {
    w -= 0.5 * dt * ((sfx[s0 + k] + fx[k]) * vx[nd[k]] + (sfy[s0 + k] + fy[k]) * vy[nd[k]]);
    sfx[s0 + k] = fx[k];
    sfy[s0 + k] = fy[k];
  }
  return w;
}

}  // namespace shatter::joint
