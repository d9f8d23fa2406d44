#!/usr/bin/env python3
"""FE MTU length change against the skeleton's 1D path length change, per muscle, over a run of
examples/abduction/abduction.xml (or any trial whose <muscle> elements name `paths`).

    /usr/bin/python3 examples/abduction/compare_paths.py RUN_DIR [RUN_DIR ...] [--label NAME ...]

Reads RUN_DIR/muscle_paths.csv (time, muscle, FE MTU length, 1D path length) and RUN_DIR/ik.mot
(the coordinates, for the glenohumeral elevation shoulder_ele at each row). Changes are taken
from the cycle's first row (t = 0, elevation 0). Per muscle and run it prints and writes
(RUN_DIR/path_comparison.csv):
  the elevation range the run covered [deg],
  dL_fe, dL_path: the length changes at the last row [mm],
  r: the Pearson correlation of the two lengths over the rows,
  slope: the least-squares slope of dL_fe on dL_path (1 = the FE MTU changes length as the
         1D path does), and the ratio dL_fe / dL_path at the last row;
  the same for the mean length of the MTU's fibre bundles (RUN_DIR/lines_of_action.csv,
  bundle >= 0): dL_bundles, r_bundles, slope_bundles (NaN without that file).
With matplotlib it also draws RUN_DIR/path_comparison.png (length change against elevation).
"""
import csv
import math
import os
import sys


def read_mot(path):
    """time list and {label: values} of an OpenSim .mot (header up to 'endheader')."""
    with open(path) as f:
        lines = f.read().splitlines()
    try:
        end = next(i for i, l in enumerate(lines) if l.strip().lower() == "endheader")
    except StopIteration:
        sys.exit(f"{path}: no 'endheader' line")
    degrees = any(l.strip().lower() == "indegrees=yes" for l in lines[:end])
    labels = lines[end + 1].split("\t")
    cols = {l: [] for l in labels}
    for n, l in enumerate(lines[end + 2:], start=end + 3):
        if not l.strip():
            continue
        v = l.split("\t")
        if len(v) != len(labels):
            sys.exit(f"{path}:{n}: {len(v)} values, {len(labels)} labels")
        for k, x in zip(labels, v):
            cols[k].append(float(x))
    return cols[labels[0]], cols, degrees


def interp(ts, ys, t):
    if t <= ts[0]:
        return ys[0]
    for i in range(1, len(ts)):
        if t <= ts[i]:
            s = (t - ts[i - 1]) / (ts[i] - ts[i - 1])
            return ys[i - 1] + s * (ys[i] - ys[i - 1])
    return ys[-1]


def pearson(x, y):
    n = len(x)
    mx, my = sum(x) / n, sum(y) / n
    sxy = sum((a - mx) * (b - my) for a, b in zip(x, y))
    sxx = sum((a - mx) ** 2 for a in x)
    syy = sum((b - my) ** 2 for b in y)
    return sxy / math.sqrt(sxx * syy) if sxx > 0 and syy > 0 else float("nan")


def compare(run):
    rows = {}
    path = os.path.join(run, "muscle_paths.csv")
    if not os.path.exists(path):
        sys.exit(f"{path}: missing (the trial's <muscle> elements need a 'paths' attribute)")
    with open(path) as f:
        reader = csv.DictReader(l for l in f if not l.startswith("#"))
        for r in reader:
            rows.setdefault(r["muscle"], []).append(
                (float(r["time"]), float(r["mtu_length"]), float(r["path_length"])))
    # Mean length of the fibre bundles (lines_of_action.csv, bundle >= 0) per (time, muscle): for
    # a broad or hood-shaped MTU (the deltoid) the centroids of its whole cross-sections zigzag,
    # and its bundles follow its fibres better.
    bundles = {}
    loa = os.path.join(run, "lines_of_action.csv")
    if os.path.exists(loa):
        pts = {}
        with open(loa) as f:
            for r in csv.DictReader(l for l in f if not l.startswith("#")):
                b = int(r["bundle"])
                if b >= 0:
                    pts.setdefault((r["time"], r["muscle"], b), []).append(
                        (int(r["point"]), float(r["x"]), float(r["y"]), float(r["z"])))
        for (t, m, b), p in pts.items():
            p.sort()
            length = sum(math.dist(p[i - 1][1:], p[i][1:]) for i in range(1, len(p)))
            bundles.setdefault((float(t), m), []).append(length)
    ts, cols, degrees = read_mot(os.path.join(run, "ik.mot"))
    if "shoulder_ele" not in cols:
        sys.exit(f"{run}/ik.mot: no shoulder_ele column")
    ele = [v if degrees else math.degrees(v) for v in cols["shoulder_ele"]]
    out = []
    for m, r in rows.items():
        r = [x for x in r if x[0] >= -1e-9]  # the cycle (positioning outputs, if any, left out)
        if len(r) < 3:
            continue
        t0, L0, P0 = r[0]
        dL = [x[1] - L0 for x in r]
        dP = [x[2] - P0 for x in r]
        e = [interp(ts, ele, x[0]) for x in r]
        sxx = sum(p * p for p in dP)
        slope = sum(a * b for a, b in zip(dL, dP)) / sxx if sxx > 0 else float("nan")
        B = [sum(bundles[(x[0], m)]) / len(bundles[(x[0], m)]) if (x[0], m) in bundles else float("nan") for x in r]
        dB = [b - B[0] for b in B]
        slope_b = sum(a * b for a, b in zip(dB, dP)) / sxx if sxx > 0 else float("nan")
        out.append({
            "dL_bundles": dB[-1], "r_bundles": pearson(B, [x[2] for x in r]), "slope_bundles": slope_b,
            "muscle": m, "t_end": r[-1][0], "elevation_start": e[0], "elevation_end": e[-1],
            "dL_fe": dL[-1], "dL_path": dP[-1], "r": pearson([x[1] for x in r], [x[2] for x in r]),
            "slope": slope, "ratio_end": dL[-1] / dP[-1] if dP[-1] != 0 else float("nan"),
            "series": (e, dL, dP, dB)})
    with open(os.path.join(run, "path_comparison.csv"), "w") as f:
        keys = ["muscle", "t_end", "elevation_start", "elevation_end", "dL_fe", "dL_path", "r", "slope", "ratio_end",
                "dL_bundles", "r_bundles", "slope_bundles"]
        f.write(",".join(keys) + "\n")
        for o in out:
            f.write(",".join(o[k] if k == "muscle" else f"{o[k]:.6g}" for k in keys) + "\n")
    return out


def main():
    args = sys.argv[1:]
    if not args or args[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if args else 2
    runs = [a for a in args if not a.startswith("--")]
    for run in runs:
        out = compare(run)
        print(f"{run}:")
        print(f"  {'muscle':14s} {'elevation':>13s} {'dL_fe':>8s} {'dL_path':>8s} {'r':>6s} {'slope':>6s} {'ratio':>6s}"
              f"  {'dL_bundles':>10s} {'r_b':>6s} {'slope_b':>7s}")
        for o in out:
            print(f"  {o['muscle']:14s} {o['elevation_start']:5.1f}-{o['elevation_end']:5.1f} deg "
                  f"{o['dL_fe']:8.2f} {o['dL_path']:8.2f} {o['r']:6.3f} {o['slope']:6.3f} {o['ratio_end']:6.3f}"
                  f"  {o['dL_bundles']:10.2f} {o['r_bundles']:6.3f} {o['slope_bundles']:7.3f}")
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            continue
        fig, ax = plt.subplots(figsize=(6.5, 4.2))
        for i, o in enumerate(out):
            e, dL, dP, dB = o["series"]
            c = f"C{i}"
            ax.plot(e, dL, color=c, label=f"{o['muscle']} FE centroid line")
            if not all(math.isnan(b) for b in dB):
                ax.plot(e, dB, color=c, ls=":", label=f"{o['muscle']} FE bundles (mean)")
            ax.plot(e, dP, color=c, ls="--", label=f"{o['muscle']} Wu 1D path")
        ax.set_xlabel("glenohumeral elevation [deg]")
        ax.set_ylabel("length change from 0 deg [mm]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, ncol=2)
        ax.set_title(os.path.basename(os.path.normpath(run)), fontsize=9)
        fig.tight_layout()
        fig.savefig(os.path.join(run, "path_comparison.png"), dpi=120)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
