#!/usr/bin/env python3
"""Mesh convergence of the lines of action: two runs of the same trial on two resolutions of the
same model (e.g. box_lift_fv.xml and box_lift_fv_default.xml with --isometric 1 --at-reference),
compared line by line for one muscle.

    /usr/bin/python3 bench/lines_convergence.py COARSE_DIR FINE_DIR [--muscle subscapularis] [--time T]

Reads DIR/lines_of_action.csv of both (time, muscle, bundle, point, x, y, z; bundle -1 is the whole
MTU, 0..5 the fibre bundles). The bundles are angular sectors chosen on each mesh on its own, so
their numbers need not agree: each fine bundle is matched to a coarse one (the assignment with the
smallest summed distance of the reference lines). A line's points are compared at equal arc-length
fractions (41 points per line). Printed, per line and over all six bundles (mean +- SD of the
point distances, max) [mm]:
  reference: the two meshes' lines at the first time (the geometry the meshes resolve);
  loaded:    the two meshes' lines at time T (default: the last time both runs reached);
  shift:     the difference of the two meshes' line displacements from their own reference,
             |(x_f(T) - x_f(0)) - (x_c(T) - x_c(0))|: what the refinement changes in the response.
The study (Methods, mesh convergence) reports 0.48 +- 0.60 mm between its two meshes for a fully
activated subscapularis.
"""
import csv
import itertools
import math
import sys


def read_lines(run, muscle):
    """{time: {bundle: [(x, y, z), ...]}} for one muscle."""
    out = {}
    with open(f"{run}/lines_of_action.csv") as f:
        for r in csv.DictReader(l for l in f if not l.startswith("#")):
            if r["muscle"] != muscle:
                continue
            out.setdefault(float(r["time"]), {}).setdefault(int(r["bundle"]), []).append(
                (int(r["point"]), (float(r["x"]), float(r["y"]), float(r["z"]))))
    if not out:
        sys.exit(f"{run}/lines_of_action.csv: no rows for muscle '{muscle}'")
    for t in out:
        for b in out[t]:
            out[t][b] = [p for _, p in sorted(out[t][b])]
    return out


def resample(line, n=41):
    """n points at equal arc-length fractions of a polyline."""
    seg = [math.dist(line[i - 1], line[i]) for i in range(1, len(line))]
    total = sum(seg)
    if total == 0:
        return [line[0]] * n
    out, i, acc = [], 0, 0.0
    for k in range(n):
        s = total * k / (n - 1)
        while i < len(seg) - 1 and acc + seg[i] < s:
            acc += seg[i]
            i += 1
        f = 0.0 if seg[i] == 0 else min(max((s - acc) / seg[i], 0.0), 1.0)
        a, b = line[i], line[i + 1]
        out.append(tuple(a[j] + f * (b[j] - a[j]) for j in range(3)))
    return out


def stats(d):
    m = sum(d) / len(d)
    sd = math.sqrt(sum((x - m) ** 2 for x in d) / max(len(d) - 1, 1))
    return m, sd, max(d)


def main():
    args = sys.argv[1:]
    if len(args) < 2 or args[0] in ("-h", "--help"):
        print(__doc__)
        return 0 if args and args[0] in ("-h", "--help") else 2
    coarse, fine = args[0], args[1]
    muscle, t_req = "subscapularis", None
    if "--muscle" in args:
        muscle = args[args.index("--muscle") + 1]
    if "--time" in args:
        t_req = float(args[args.index("--time") + 1])
    A, B = read_lines(coarse, muscle), read_lines(fine, muscle)
    t0 = min(set(A) & set(B))
    t1 = t_req if t_req is not None else max(set(A) & set(B))
    if t1 not in A or t1 not in B:
        sys.exit(f"time {t1} is not in both runs (common: {sorted(set(A) & set(B))[:3]} ... {max(set(A) & set(B))})")
    bundles = sorted(b for b in A[t0] if b >= 0)
    ref_a = {b: resample(A[t0][b]) for b in A[t0]}
    ref_b = {b: resample(B[t0][b]) for b in B[t0]}
    # Match the fine bundles to the coarse ones by their reference lines.
    def cost(perm):
        return sum(sum(math.dist(p, q) for p, q in zip(ref_a[a], ref_b[b])) for a, b in zip(bundles, perm))
    best = min(itertools.permutations(sorted(b for b in B[t0] if b >= 0)), key=cost)
    match = dict(zip(bundles, best))
    match[-1] = -1
    print(f"{muscle}: {coarse} against {fine}; reference t = {t0} s, loaded t = {t1} s")
    print(f"bundle matching (coarse -> fine): {match}")
    print(f"  {'line':8s} {'reference: mean +- SD (max)':>30s} {'loaded':>24s} {'shift':>24s}")
    every = {"reference": [], "loaded": [], "shift": []}
    for a in [-1] + bundles:
        b = match[a]
        ra, rb = ref_a[a], ref_b[b]
        la, lb = resample(A[t1][a]), resample(B[t1][b])
        d_ref = [math.dist(p, q) for p, q in zip(ra, rb)]
        d_load = [math.dist(p, q) for p, q in zip(la, lb)]
        d_shift = [math.dist(tuple(lb[k][j] - rb[k][j] for j in range(3)), tuple(la[k][j] - ra[k][j] for j in range(3)))
                   for k in range(len(la))]
        if a >= 0:
            every["reference"] += d_ref
            every["loaded"] += d_load
            every["shift"] += d_shift
        row = [stats(d) for d in (d_ref, d_load, d_shift)]
        print(f"  {'MTU' if a < 0 else 'bundle ' + str(a):8s} " +
              " ".join(f"{m:10.2f} +- {sd:5.2f} ({mx:5.2f})" for m, sd, mx in row))
    row = [stats(every[k]) for k in ("reference", "loaded", "shift")]
    print(f"  {'bundles':8s} " + " ".join(f"{m:10.2f} +- {sd:5.2f} ({mx:5.2f})" for m, sd, mx in row))
    return 0


if __name__ == "__main__":
    sys.exit(main())
