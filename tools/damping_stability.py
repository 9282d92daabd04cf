#!/usr/bin/python3
"""The stable step of the central-difference scheme with viscous damping, by the treatment of
the damping force (issue 32: the seed's damping, beta = 1, shortens the beam's step by 1.78x).

    /usr/bin/python3 tools/damping_stability.py [XI ...]     (default 0.3 0.609 1.0)

One mode x'' = -w^2 x - 2 xi w x', steps of dt, Omega = w dt. Each scheme's amplification
matrix is formed and its largest stable Omega (spectral radius <= 1 from Omega = 0 up) found by
bisection; 2 is the undamped limit. The beam's effective xi: its step estimate is 4.78e-9 s with
the damping and 8.51e-9 s without (`shatter check scenes/lg-beam/ANG-FTG.toml`, issue 32), and
sqrt(1 + xi^2) - xi = 4.78 / 8.51 gives xi = 0.609.

Schemes (the damping force evaluated with the velocity):
  lagged      v^{n-1/2}, what the engine does (systems/integrator): Omega <= 2 (sqrt(1 + xi^2) - xi)
  predicted   v^{n-1/2} + dt/2 a_elastic^n: a second pass (the damping after the elastic forces
              and their gather), explicit
  previous    v^{n-1/2} + dt/2 a_elastic^{n-1}: no second pass, the elastic acceleration of the
              step before
  extrapolated 1.5 v^{n-1/2} - 0.5 v^{n-3/2}: no second pass
  implicit    (v^{n-1/2} + v^{n+1/2}) / 2: needs a solve with M + dt/2 C (C is not diagonal)
"""
import sys

import numpy as np


def matrix(scheme, om, xi):
    """Amplification matrix of one step, state (x_n, x_{n-1}, v_{n-1/2}, v_{n-3/2}); v^{n+1/2} =
    v^{n-1/2} + dt (-w^2 x_n - c v_d), x_{n+1} = x_n + dt v^{n+1/2}, in units dt = 1."""
    w2, c = om * om, 2 * xi * om
    # v+ = kx x_n + kxm x_{n-1} + kv v- + kvm v--
    kx, kxm, kv, kvm = -w2, 0.0, 1.0, 0.0
    if scheme == "lagged":
        kv -= c
    elif scheme == "predicted":
        kx += c * w2 / 2
        kv -= c
    elif scheme == "previous":
        kxm += c * w2 / 2
        kv -= c
    elif scheme == "extrapolated":
        kv -= 1.5 * c
        kvm += 0.5 * c
    elif scheme == "implicit":
        d = 1 + c / 2
        kx, kv = -w2 / d, (1 - c / 2) / d
    else:
        raise ValueError(scheme)
    v = [kx, kxm, kv, kvm]
    return np.array([[1 + kx, kxm, kv, kvm], [1, 0, 0, 0], v, [0, 0, 1, 0]])


def stable(scheme, om, xi):
    return max(abs(np.linalg.eigvals(matrix(scheme, om, xi)))) <= 1 + 1e-12


def limit(scheme, xi, top=4.0):
    """The largest Omega such that every step below it is stable (scan, then bisection)."""
    grid = np.linspace(1e-3, top, 4000)
    last = 0.0
    for om in grid:
        if not stable(scheme, om, xi):
            break
        last = om
    lo, hi = last, min(last + grid[1] - grid[0], top)
    for _ in range(40):
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if stable(scheme, mid, xi) else (lo, mid)
    return lo


def main():
    if any(a in ("-h", "--help") for a in sys.argv[1:]):
        print(__doc__)
        return
    try:
        xis = [float(a) for a in sys.argv[1:]] or [0.3, 0.609, 1.0]
    except ValueError as e:
        sys.exit(f"damping_stability.py: expected damping ratios xi (numbers), got {sys.argv[1:]!r}: {e}")
    schemes = ["lagged", "predicted", "previous", "extrapolated", "implicit"]
    print("| xi | closed form (lagged) | " + " | ".join(schemes) + " |")
    print("|---" * (len(schemes) + 2) + "|")
    for xi in xis:
        cf = 2 * (np.sqrt(1 + xi * xi) - xi)
        print(f"| {xi:g} | {cf:.3f} | " + " | ".join(f"{limit(s, xi):.3f}" for s in schemes) + " |")


if __name__ == "__main__":
    main()
