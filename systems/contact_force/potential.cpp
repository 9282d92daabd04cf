#include "systems/contact_force/potential.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/core/parts.h"

namespace shatter {

namespace {

uint64_t bits_of(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// One role: the edges of triangle c (indices c0..c2 into px/py) against triangle t. With
// kSkipOutside an edge whose ends are both outside one side of t is left out before its
// divisions (it would integrate nothing); without, every edge goes through the clip (the
// oracle of the skip's test).
template <bool kSkipOutside>
double role(const double* px, const double* py, const int c[3], const int t[3], double pn, double* fx, double* fy) {
  const double ta2 = (px[t[1]] - px[t[0]]) * (py[t[2]] - py[t[0]]) - (px[t[2]] - px[t[0]]) * (py[t[1]] - py[t[0]]);
  if (!(ta2 > 0)) return 0;
  // Above this a numerator's quotient by ta2 keeps its sign (it cannot round to zero). The
  // margin 2^-600 keeps tiny itself a normal number: subnormal operands cost a microcode assist.
  const double tiny = ta2 * 0x1p-600;
  double inside = 0;
  for (int e = 0; e < 3; ++e) {
    const int p = c[e], q = c[(e + 1) % 3];
    const double X0 = px[p], Y0 = py[p], DX = px[q] - X0, DY = py[q] - Y0;
    const double X1 = X0 + DX, Y1 = Y0 + DY;
    // Barycentric coordinate of target node k along the edge, linear in s:
    // lambda_k(s) = twice the area of (X(s), t_{k+1}, t_{k+2}) over ta2.
    double l0[3], l1[3];
    bool outside = false;
    for (int k = 0; k < 3; ++k) {
      const int u = t[(k + 1) % 3], v = t[(k + 2) % 3];
      l0[k] = (px[u] - X0) * (py[v] - Y0) - (px[v] - X0) * (py[u] - Y0);
      l1[k] = (px[u] - X1) * (py[v] - Y1) - (px[v] - X1) * (py[u] - Y1);
      outside = outside || (l0[k] < -tiny && l1[k] < -tiny);
    }
    // Both ends strictly outside one side of the target: the clip below would leave s0 >= s1
    // (lambda_k < 0 at both ends puts its root at or beyond an end), so the edge integrates
    // nothing and its divisions are not taken.
    if (kSkipOutside && outside) continue;
    for (int k = 0; k < 3; ++k) {
      l0[k] /= ta2;
      l1[k] /= ta2;
    }
    // Clip s in [0, 1] to lambda_k >= 0 for all k.
    double s0 = 0, s1 = 1;
    for (int k = 0; k < 3 && s0 < s1; ++k) {
      const double a = l0[k], d = l1[k] - l0[k];
      if (d == 0) {
        if (a < 0) s1 = -1;
        continue;
      }
      const double r = -a / d;
      if (d > 0) s0 = std::max(s0, r);
      else s1 = std::min(s1, r);
    }
    if (!(s0 < s1)) continue;
    // Breakpoints of min_k lambda_k inside (s0, s1).
    double br[5] = {s0, 0, 0, 0, 0};
    int nb = 1;
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j) {
        const double d = (l1[i] - l0[i]) - (l1[j] - l0[j]);
        if (d == 0) continue;
        const double r = (l0[j] - l0[i]) / d;
        if (r > s0 && r < s1) br[nb++] = r;
      }
    for (int i = 2; i < nb; ++i) {  // at most three, all positive: sorted in place
      const double v = br[i];
      int k = i;
      for (; k > 1 && br[k - 1] > v; --k) br[k] = br[k - 1];
      br[k] = v;
    }
    br[nb++] = s1;
    // Outward normal of the contactor edge times its length (counter-clockwise triangle).
    const double nx = DY, ny = -DX;
    double m0 = 0, m1 = 0, mt[3] = {0, 0, 0};  // integrals of (1-s) phi, s phi, lambda_k phi over s
    for (int piece = 0; piece + 1 < nb; ++piece) {
      const double a = br[piece], b = br[piece + 1];
      if (!(b > a)) continue;
      const double ss[3] = {a, 0.5 * (a + b), b}, w[3] = {(b - a) / 6, 4 * (b - a) / 6, (b - a) / 6};
      for (int g = 0; g < 3; ++g) {
        const double s = ss[g];
        double lk[3];
        for (int k = 0; k < 3; ++k) lk[k] = l0[k] + s * (l1[k] - l0[k]);
        const double phi = 3.0 * std::min({lk[0], lk[1], lk[2]});
        m0 += w[g] * (1 - s) * phi;
        m1 += w[g] * s * phi;
        for (int k = 0; k < 3; ++k) mt[k] += w[g] * lk[k] * phi;
      }
    }
    fx[p] -= pn * nx * m0;
    fy[p] -= pn * ny * m0;
    fx[q] -= pn * nx * m1;
    fy[q] -= pn * ny * m1;
    for (int k = 0; k < 3; ++k) {
      fx[t[k]] += pn * nx * mt[k];
      fy[t[k]] += pn * ny * mt[k];
    }
    inside += (s1 - s0) * std::sqrt(DX * DX + DY * DY);
  }
  return inside;
}

}  // namespace

template <bool kSkipOutside>
double pair_force(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]) {
  for (int k = 0; k < 6; ++k) fx[k] = fy[k] = 0;
  // Most candidate pairs are only within the buffer: where the two bounding boxes are apart
  // no edge point of one lies in the other, and both roles would integrate nothing.
  if (boxes_apart(px, py)) return 0;
  const int A[3] = {0, 1, 2}, B[3] = {3, 4, 5};
  return role<kSkipOutside>(px, py, A, B, penalty, fx, fy) + role<kSkipOutside>(px, py, B, A, penalty, fx, fy);
}

double pair_normal_force(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]) {
  return pair_force<true>(px, py, penalty, fx, fy);
}

double pair_normal_force_every_edge(const double px[6], const double py[6], double penalty, double fx[6], double fy[6]) {
  return pair_force<false>(px, py, penalty, fx, fy);
}

void potential_contact(const Model& model, State& state, const StepInfo& step, Part part) {
  const auto& T = model.triangles;
  const auto& C = model.contact;
  auto& S = state.contact;
  const double* x = state.nodes.x.data();
  const double* y = state.nodes.y.data();
  const double* vx = state.nodes.vx.data();
  const double* vy = state.nodes.vy.data();
  const double dt = step.dt;
  const std::size_t m = S.a.size();
  for_part(std::size_t{0}, m, 256, part, [&](std::size_t rb, std::size_t re) {
    for (std::size_t k = rb; k != re; ++k) {
      const uint32_t a = S.a[k], b = S.b[k], l = S.law[k];
      const uint32_t nd[6] = {T.n0[a], T.n1[a], T.n2[a], T.n0[b], T.n1[b], T.n2[b]};
      double px[6], py[6], fx[6], fy[6], gx[6] = {0, 0, 0, 0, 0, 0}, gy[6] = {0, 0, 0, 0, 0, 0};
      for (int i = 0; i < 6; ++i) {
        px[i] = x[nd[i]];
        py[i] = y[nd[i]];
      }
      // A quiet pair whose boxes are apart would be written what it holds (+0 slots, slip and
      // spring, +0 work added, not touching): nothing to do.
      if (S.quiet[k] && boxes_apart(px, py)) continue;
      const bool alive = state.triangles.alive[a] && state.triangles.alive[b];
      const double len = alive ? pair_normal_force(px, py, C.normal_penalty[l], fx, fy) : 0.0;
      if (!alive)
        for (int i = 0; i < 6; ++i) fx[i] = fy[i] = 0;
      // A quiet pair left without a normal force (its boxes overlap, its triangles do not) would
      // also be written what it holds: no friction without len > 0, so +0 slots, slip and spring,
      // and +0 work added (never -0: a sum is -0 only of two -0, and a pair's work starts at +0).
      // Leaving its slot lines unwritten also keeps them valid in the other core's cache.
      if (S.quiet[k] && !(len > 0)) {
        uint64_t any = 0;
        for (int i = 0; i < 6; ++i) any |= bits_of(fx[i]) | bits_of(fy[i]);
        if (any == 0) continue;
      }
      // Friction on the normal force's tangent.
      double Fx = fx[0] + fx[1] + fx[2], Fy = fy[0] + fy[1] + fy[2];
      const double Fn = std::sqrt(Fx * Fx + Fy * Fy);
      const double mu = C.friction[l];
      double spring = 0;
      if (mu > 0 && Fn > 0 && len > 0) {
        const double nx = Fx / Fn, ny = Fy / Fn, tx = -ny, ty = nx;
        double wa = 0, wb = 0, va = 0, vb = 0, fa[3], fb[3];
        for (int i = 0; i < 3; ++i) {
          fa[i] = std::sqrt(fx[i] * fx[i] + fy[i] * fy[i]);
          fb[i] = std::sqrt(fx[3 + i] * fx[3 + i] + fy[3 + i] * fy[3 + i]);
          wa += fa[i];
          wb += fb[i];
        }
        for (int i = 0; i < 3; ++i) {
          fa[i] /= wa;
          fb[i] = wb > 0 ? fb[i] / wb : 1.0 / 3.0;
          va += fa[i] * (vx[nd[i]] * tx + vy[nd[i]] * ty);
          vb += fb[i] * (vx[nd[3 + i]] * tx + vy[nd[3 + i]] * ty);
        }
        const double h = 0.5 * (T.h[a] + T.h[b]);
        const double kt = C.tangential_penalty[l] / h * len;  // N/m per m of slip
        double u = S.slip[k] + dt * (va - vb);
        double ft = -kt * u;
        const double cap = mu * Fn;
        if (std::abs(ft) > cap) {
          ft = ft > 0 ? cap : -cap;
          u = -ft / kt;
        }
        S.slip[k] = u;
        spring = 0.5 * kt * u * u;
        for (int i = 0; i < 3; ++i) {
          gx[i] = ft * tx * fa[i];
          gy[i] = ft * ty * fa[i];
          gx[3 + i] = -ft * tx * fb[i];
          gy[3 + i] = -ft * ty * fb[i];
        }
      } else {
        S.slip[k] = 0;
      }
      // Work on the pair, trapezoidal in time (as for joints), normal and friction apart.
      double wn = 0, wf = 0;
      uint64_t bits = bits_of(S.slip[k]) | bits_of(spring);  // all +0: the pair is quiet
      for (int i = 0; i < 6; ++i) {
        const std::size_t s = 6 * k + i;
        const double ox = S.fx[s] - S.ffx[s], oy = S.fy[s] - S.ffy[s];
        wn -= 0.5 * dt * ((ox + fx[i]) * vx[nd[i]] + (oy + fy[i]) * vy[nd[i]]);
        wf -= 0.5 * dt * ((S.ffx[s] + gx[i]) * vx[nd[i]] + (S.ffy[s] + gy[i]) * vy[nd[i]]);
        S.fx[s] = fx[i] + gx[i];
        S.fy[s] = fy[i] + gy[i];
        S.ffx[s] = gx[i];
        S.ffy[s] = gy[i];
        bits |= bits_of(S.fx[s]) | bits_of(S.fy[s]) | bits_of(gx[i]) | bits_of(gy[i]);
      }
      S.normal_work[k] += wn;
      S.friction_work[k] += wf;
      S.spring_energy[k] = spring;
      S.touching[k] = len > 0;
      S.quiet[k] = bits == 0 && !(len > 0);
    }
  });
}

}  // namespace shatter
