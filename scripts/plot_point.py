#!/usr/bin/env python3
"""Figures of one material point: stress_strain.png (stress against strain, coloured by stage)
and the tangent wave speed against strain (the paper's Fig. 8). Usage: plot_point.py DIR [TITLE]"""
import os
import sys
import textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def main():
    d = sys.argv[1]
    title = sys.argv[2] if len(sys.argv) > 2 else os.path.basename(d)
    data = np.genfromtxt(os.path.join(d, "point.csv"), delimiter=",", names=True, dtype=None, encoding="utf-8")
    data = np.atleast_1d(data)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    stages = data["stage"]
    for st in dict.fromkeys(stages):
        sel = stages == st
        a1.plot(data["strain"][sel], data["stress_MPa"][sel], ".", ms=2, label=str(st))
        a2.plot(data["strain"][sel], data["speed_m_per_s"][sel], ".", ms=2, label=str(st))
    a1.set_xlabel("strain")
    a1.set_ylabel("stress (MPa)")
    a1.set_title("\n".join(textwrap.wrap(title, 50)))
    a1.legend(markerscale=5)
    a1.grid(alpha=0.3)
    a2.set_xlabel("strain")
    a2.set_ylabel("C = sqrt(dsigma/deps / rho) (m/s)")
    a2.set_title("tangent wave speed (Fig. 8)")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "stress_strain.png"), dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
