#!/usr/bin/python3
"""Algorithm 1's sweep in numpy: what `flowlayer sweep DUMP --drum-radius R` computes.

    algorithm1_sweep.py DUMP --drum-radius R [--out FILE]

The reference side of bench/numpy/sweep_vs_numpy.sh, written as a vectorised numpy program
from the definition in doc/analysis.md ("Algorithm 1 as implemented"), with the defaults of
`flowlayer sweep`: the 55 intervals of the grid 0, 0.1, ..., 1; bin widths of 1..5 mean
diameters; speeds normalised by the 3D maximum; V the mean in-plane speed; the drum filter
(Vx >= 0, Vz <= 0, inside 0.95 R about x = z = 0); g = 9.81; quasi-static below 1e-3, gaseous
above 0.3. Input: a LIGGGHTS/LAMMPS `dump custom` text file (plain or gzip) whose ATOMS header
names x y z (or xu yu zu), vx vy vz and radius (or diameter). Output: the CSV of
`flowlayer sweep` (same columns, 9 significant digits).
"""
import argparse
import gzip
import io
import sys

import numpy as np

COLUMNS = ("vmin,vmax,frames,defined,h_mean,h_min,h_max,I_mean,I_min,I_max,quasi_static,dense,"
           "gaseous,undefined,n_flowing_mean,v_mean,theta_deg_mean,dh_dx_mean,dh_dx_min,dh_dx_max")
FACTORS = np.array([1, 2, 3, 4, 5])  # bin widths in mean diameters
GRAVITY = 9.81
QUASI_STATIC_BELOW, GASEOUS_ABOVE = 1e-3, 0.3
INTERVALS = [(a / 10, b / 10) for a in range(11) for b in range(a + 1, 11)]


def frames(path):
    """Yield (columns, atoms block as text) per frame of a dump."""
    opener = gzip.open if open(path, "rb").read(2) == b"\x1f\x8b" else open
    with opener(path, "rb") as f:
        data = f.read()
    pos = 0
    while True:
        head = data.find(b"ITEM: ATOMS", pos)
        if head < 0:
            return
        header_end = data.index(b"\n", head)
        names = data[head + len(b"ITEM: ATOMS"):header_end].split()
        end = data.find(b"ITEM:", header_end)
        end = len(data) if end < 0 else end
        yield [c.decode() for c in names], data[header_end + 1:end]
        pos = end


def frame_arrays(names, block):
    """Positions, velocities (N x 3) and diameters of one frame."""
    pos = ["x", "y", "z"] if "x" in names else ["xu", "yu", "zu"]
    size = "radius" if "radius" in names else "diameter"
    cols = [names.index(c) for c in pos + ["vx", "vy", "vz", size]]
    a = np.loadtxt(io.BytesIO(block), usecols=cols, ndmin=2)
    d = a[:, 6] * (2.0 if size == "radius" else 1.0)
    return a[:, 0:3], a[:, 3:6], d


def bins_of(x, xmin, xmax, width, n):
    """Finest bin index per particle (doc/analysis.md, item 7)."""
    kd = max(1.0, np.ceil((xmax - xmin) / width))
    if kd <= max(1024.0, 4.0 * n):
        u = (x - xmin) * (1.0 / width)
        return np.minimum(np.where(u > 0.0, u, 0.0).astype(np.int64), int(kd) - 1)
    last = min(kd, 4.0e18) - 1.0
    return np.minimum(np.maximum(0.0, np.floor((x - xmin) / width)), last).astype(np.int64)


def thickness(j, z):
    """Per non-empty bin of the sorted bin indices j: index, count, max z - min z."""
    starts = np.flatnonzero(np.r_[True, j[1:] != j[:-1]])
    counts = np.diff(np.r_[starts, j.size])
    t = np.maximum.reduceat(z, starts) - np.minimum.reduceat(z, starts)
    return j[starts], counts, t


def slope(index, counts, t, xmin, width):
    """Least-squares slope of t_k against the bin centre over bins with >= 2 particles."""
    keep = counts >= 2
    if keep.sum() < 2:
        return None
    xc = xmin + (index[keep] + 0.5) * width
    tk = t[keep]
    dx = xc - xc.mean()
    sxx = np.sum(dx * dx)
    return float(np.sum(dx * (tk - tk.mean())) / sxx) if sxx > 0.0 else None


def interval_result(p, v, d, sp):
    """Algorithm 1 for one interval's flowing set: n, d, V, theta, h, I, slope (None: undefined)."""
    n = d.size
    r = {"n": n, "d": None, "v": None, "theta": None, "h": None, "I": None, "slope": None}
    if n == 0:
        return r
    r["d"], r["v"] = d.sum() / n, sp.sum() / n
    r1, r2 = v[:, 0].sum() / n, v[:, 2].sum() / n
    rip = np.hypot(r1, r2)
    if rip > 0.0:
        r["theta"] = np.arctan2(r2, r1)
    if n < 2 or not rip > 0.0:
        return r
    c, s = r1 / rip, r2 / rip
    x = c * p[:, 0] + s * p[:, 2]
    z = -s * p[:, 0] + c * p[:, 2]
    xmin, xmax = x.min(), x.max()
    j = bins_of(x, xmin, xmax, r["d"], n)
    order = np.argsort(j, kind="stable")
    j, z = j[order], z[order]
    per_width = [thickness(j // k, z) for k in FACTORS]
    hb = np.array([t.mean() for _, _, t in per_width])
    mid = np.argsort(hb, kind="stable")[len(FACTORS) // 2]
    r["h"] = h = hb[mid]
    r["slope"] = slope(*per_width[mid], xmin, FACTORS[mid] * r["d"])
    cos = abs(np.cos(r["theta"]))
    if h > 0.0 and c != 0.0 and cos > 0.0:
        r["I"] = 2.5 * r["v"] * r["d"] / (h * np.sqrt(GRAVITY * h * cos))
    return r


def frame_results(p, v, d, radius):
    """One result per interval of INTERVALS for one frame."""
    v3 = np.sqrt(np.sum(v * v, axis=1))
    vmax = v3.max()
    if not vmax > 0.0:
        return [{"n": 0, "d": None, "v": None, "theta": None, "h": None, "I": None, "slope": None}] * len(INTERVALS)
    lim = 0.95 * radius
    keep = (v[:, 0] >= 0.0) & (v[:, 2] <= 0.0) & (p[:, 0] ** 2 + p[:, 2] ** 2 < lim * lim)
    vn = v3[keep] / vmax
    order = np.argsort(vn, kind="stable")  # every interval is then a slice
    vn, p, v, d = vn[order], p[keep][order], v[keep][order], d[keep][order]
    sp = np.sqrt(v[:, 0] ** 2 + v[:, 2] ** 2)
    lo = np.searchsorted(vn, [a for a, _ in INTERVALS], side="left")
    hi = np.searchsorted(vn, [b for _, b in INTERVALS], side="right")
    return [interval_result(p[i:k], v[i:k], d[i:k], sp[i:k]) for i, k in zip(lo, hi)]


def regime(i):
    if i is None:
        return "undefined"
    return "quasi_static" if i < QUASI_STATIC_BELOW else "gaseous" if i > GASEOUS_ABOVE else "dense"


def g9(x):
    return "" if x is None else format(float(x), ".9g")


def summary_row(iv, rs):
    """The sweep row of one interval over the frames' results rs."""
    f = len(rs)
    hs = [r["h"] for r in rs if r["h"] is not None and r["h"] > 0.0]
    ii = [r["I"] for r in rs if r["I"] is not None]
    vs = [r["v"] for r in rs if r["v"] is not None]
    th = [r["theta"] for r in rs if r["theta"] is not None]
    sl = [r["slope"] for r in rs if r["slope"] is not None and r["h"] is not None and r["h"] > 0.0]
    reg = [regime(r["I"]) for r in rs]

    def stats(xs):
        return [np.mean(xs), min(xs), max(xs)] if xs else [None] * 3

    out = [g9(iv[0]), g9(iv[1]), str(f), str(len(ii))] + [g9(x) for x in stats(hs) + stats(ii)]
    out += [g9(reg.count(k) / f) for k in ("quasi_static", "dense", "gaseous", "undefined")]
    out += [g9(sum(r["n"] for r in rs) / f), g9(np.mean(vs) if vs else None)]
    out += [g9(np.degrees(np.mean(th)) if th else None)] + [g9(x) for x in stats(sl)]
    return ",".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dump")
    ap.add_argument("--drum-radius", type=float, required=True)
    ap.add_argument("--out")
    a = ap.parse_args()
    per_frame = [frame_results(*frame_arrays(names, block), a.drum_radius) for names, block in frames(a.dump)]
    if not per_frame:
        sys.exit(f"{a.dump}: no frames")
    lines = [COLUMNS] + [summary_row(iv, [fr[k] for fr in per_frame]) for k, iv in enumerate(INTERVALS)]
    text = "\n".join(lines) + "\n"
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


if __name__ == "__main__":
    main()
