#!/usr/bin/env python3
"""Reduces measured spectral optical constants of metals (eta, k) to the RGB triples of
crates/pathspace/src/materials/metals.rs.

Input: a folder of two-column spectral files `NAME.eta.spd` and `NAME.k.spd` (wavelength in nm, value;
`#` starts a comment), such as the `data/ior` folder Mitsuba 0.5 ships (tabulated from the luxpop
database of Palik's Handbook of Optical Constants of Solids). The data are not kept in this repository.

Reduction: each channel is the mean of eta and of k over a band of wavelengths, blue 400-500 nm, green
500-600 nm, red 600-700 nm, integrating the piecewise-linear interpolation of the table exactly
(trapezoids on the union of the table's wavelengths and the band edges). The script also prints the
normal-incidence reflectance ((n-1)^2+k^2)/((n+1)^2+k^2) each triple gives.

Usage: scenes/tools/metal_rgb.py DIR Au Ag Cu Al Cr Ni_palik
"""
import sys
from pathlib import Path

BANDS = [(600.0, 700.0), (500.0, 600.0), (400.0, 500.0)]  # R, G, B


def read(path):
    rows = []
    for line in Path(path).read_text().splitlines():
        line = line.split("#")[0].strip()
        if line:
            wl, v = line.split()[:2]
            rows.append((float(wl), float(v)))
    rows.sort()
    return rows


def interp(rows, x):
    for (x0, y0), (x1, y1) in zip(rows, rows[1:]):
        if x0 <= x <= x1:
            return y0 + (y1 - y0) * (x - x0) / (x1 - x0)
    raise ValueError(f"{x} nm outside the table [{rows[0][0]}, {rows[-1][0]}]")


def band_mean(rows, lo, hi):
    xs = sorted({lo, hi} | {x for x, _ in rows if lo < x < hi})
    area = sum(0.5 * (interp(rows, a) + interp(rows, b)) * (b - a) for a, b in zip(xs, xs[1:]))
    return area / (hi - lo)


def main():
    folder = Path(sys.argv[1])
    for name in sys.argv[2:]:
        eta = [band_mean(read(folder / f"{name}.eta.spd"), *b) for b in BANDS]
        k = [band_mean(read(folder / f"{name}.k.spd"), *b) for b in BANDS]
        r0 = [((n - 1) ** 2 + kk**2) / ((n + 1) ** 2 + kk**2) for n, kk in zip(eta, k)]
        fmt = lambda v: "(" + ", ".join(f"{x:.4f}" for x in v) + ")"
        print(f"{name:10} eta {fmt(eta)}  k {fmt(k)}  R0 {fmt(r0)}")


if __name__ == "__main__":
    main()
