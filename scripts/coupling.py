#!/usr/bin/python3
"""The sticking probability of a dustgas radial profile on a coagulation code's mass grid.

usage: scripts/coupling.py FILE.h5 M_MIN_KG M_MAX_KG N_M [IR J I]

FILE.h5 is `dustgas steady SCENE -o FILE.h5` of a scene with disk.radii_AU (layout
"dustgas record" version 2 with the table profile/, docs/coupling.md, docs/outputs.md). The coagulation code's grid is N_M masses
logarithmically spaced from M_MIN_KG to M_MAX_KG (numpy.logspace, as DustPy builds its mass
grid), which must lie inside the file's bins. Prints the shapes, the axes with their units and
p_stick[IR, J, I] (default 0 0 0): the (N_r, N_m, N_m) array DustPy takes as dust.p.stick.
Needs Debian's python3-numpy and python3-h5py (scripts/deps.sh).
"""
import sys

import h5py
import numpy as np


def scale(ds, dim, name):
    """The values of the dimension scale `name` attached to axis `dim` of dataset `ds`."""
    return ds.dims[dim][name][:]


def load(path):
    """r [AU], bin masses [kg], f_stick[r, k, i] and v_stick[k, i] [m/s] of a profile file."""
    f = h5py.File(path, "r")
    if (f.attrs.get("layout") != "dustgas record" or f.attrs.get("layout_version") != 2
            or f.attrs.get("command") != "steady" or "profile" not in f):
        sys.exit(f"{path}: not a dustgas radial profile of layout version 2 "
                 "(steady with disk.radii_AU -o FILE.h5)")
    P, V = f["sticking/f_stick"], f["sticking/v_stick_m_s"]
    r, m = scale(P, 0, "r_AU"), scale(P, 1, "m_kg")
    units = {"f_stick": P.attrs["units"], "v_stick_m_s": V.attrs["units"],
             "r_AU": P.dims[0]["r_AU"].attrs["units"],
             "m_kg": P.dims[1]["m_kg"].attrs["units"]}
    return r, m, P[:], V[:], units


def on_grid(m_bins, A, m_grid, axes):
    """A on the bins' masses -> on m_grid along `axes`, linear in ln m (exact at the bins)."""
    if m_grid[0] < m_bins[0] * (1 - 1e-12) or m_grid[-1] > m_bins[-1] * (1 + 1e-12):
        sys.exit(f"the grid {m_grid[0]:g} .. {m_grid[-1]:g} kg leaves the bins "
                 f"{m_bins[0]:g} .. {m_bins[-1]:g} kg: run dustgas on the grid's range "
                 "(mixture.distribution = mass_grid)")
    x, xg = np.log(m_bins), np.clip(np.log(m_grid), np.log(m_bins[0]), np.log(m_bins[-1]))
    for ax in axes:
        A = np.apply_along_axis(lambda a: np.interp(xg, x, a), ax, A)
    return A


def main(argv):
    if len(argv) not in (5, 8):
        sys.exit(__doc__)
    r, m, P, V, units = load(argv[1])
    m_grid = np.logspace(np.log10(float(argv[2])), np.log10(float(argv[3])), int(argv[4]))
    p_stick = on_grid(m, P, m_grid, (1, 2))  # (N_r, N_m, N_m)
    v_stick = on_grid(m, V, m_grid, (0, 1))  # (N_m, N_m), m/s: sticks below it
    ir, j, i = (int(a) for a in argv[5:8]) if len(argv) == 8 else (0, 0, 0)
    print(f"p_stick shape {p_stick.shape} units {units['f_stick']}")
    print(f"v_stick shape {v_stick.shape} units {units['v_stick_m_s']}")
    print(f"r_AU {' '.join(f'{x:.17g}' for x in r)} units {units['r_AU']}")
    print(f"m_grid_kg {m_grid[0]:.17g} .. {m_grid[-1]:.17g} units {units['m_kg']}")
    print(f"p_stick[{ir},{j},{i}] = {p_stick[ir, j, i]:.17g}")


if __name__ == "__main__":
    main(sys.argv)
