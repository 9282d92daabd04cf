#!/usr/bin/python3
"""Plot the time series of a shatter result: energies with the balance error, and every
sensor quantity. Usage: plot_series.py RESULT.h5 OUT.png  (Debian's /usr/bin/python3)."""
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(path, out):
    with h5py.File(path, "r") as f:
        s = f["series"]
        t = s["time"][:] * 1e3
        sensors = sorted(s["sensors"].keys()) if "sensors" in s else []
        quantities = []
        for name in sensors:
            for q in sorted(s["sensors"][name].keys()):
                if q not in quantities:
                    quantities.append(q)
        rows = 1 + len(quantities)
        fig, axes = plt.subplots(rows, 1, figsize=(9, 2.6 * rows), sharex=True, squeeze=False)
        ax = axes[0][0]
        for key in s["energy"].keys():
            ax.plot(t, s["energy"][key][:], label=key)
        ax.set_ylabel("energy (J/m)")
        ax.legend(fontsize=7, ncol=3)
        ax.set_title(path)
        for i, q in enumerate(quantities):
            ax = axes[i + 1][0]
            for name in sensors:
                if q in s["sensors"][name]:
                    d = s["sensors"][name][q]
                    ax.plot(t, d[:], label=name)
                    unit = d.attrs.get("units", b"")
                    unit = unit.decode() if isinstance(unit, bytes) else unit
            ax.set_ylabel(f"{q}\n({unit})", fontsize=8)
            ax.legend(fontsize=7)
        axes[-1][0].set_xlabel("time (ms)")
        fig.tight_layout()
        fig.savefig(out, dpi=110)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
