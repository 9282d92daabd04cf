#!/usr/bin/python3
"""Plot the pvb-uniaxial curves: simulated against closed form, both idealisations.
Usage: plot_pvb_uniaxial.py RESULT_DIR  (reads pvb-uniaxial.h5, writes pvb-uniaxial.png)."""
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(folder):
    with h5py.File(os.path.join(folder, "pvb-uniaxial.h5"), "r") as f:
        fig, ax = plt.subplots(figsize=(7, 4.5))
        cf = f["closed_form"]
        colours = {"plane_strain": "tab:blue", "plane_stress": "tab:red"}
        for key, c in colours.items():
            ax.plot(cf["stretch"][:], cf[key][:] / 1e6, "--", color=c, label=f"closed form, {key.replace('_', ' ')}")
            g = f[key]
            ax.plot(g["stretch"][:], g["nominal_stress_simulated"][:] / 1e6, "-", color=c, lw=2,
                    label=f"simulated, {key.replace('_', ' ')}")
            stop = g.attrs.get("stopped", "")
            stop = stop.decode() if isinstance(stop, bytes) else stop
            if stop and not stop.startswith("reached"):
                ax.plot(g["stretch"][-1], g["nominal_stress_simulated"][-1] / 1e6, "x", color=c, ms=10)
        ax.set_xlabel("stretch")
        ax.set_ylabel("nominal stress (MPa)")
        ax.set_title("PVB, Mooney-Rivlin (mu1 5.212, mu2 -3.264, K1 20 MPa): uniaxial tension\n"
                     "x: the simulation stops where the fit loses stability", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(os.path.join(folder, "pvb-uniaxial.png"), dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        sys.exit(__doc__)
    main(sys.argv[1])
