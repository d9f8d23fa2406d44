#!/usr/bin/env python3
"""Writes abduction.mot: the Wu model's glenohumeral elevation (shoulder_ele) from 0 to 90 deg
in 3 s with a cosine ramp (zero velocity at both ends), held for 0.1 s before and 0.2 s after,
at 100 Hz. The other coordinates are not in the file: the trial holds them at q_ref.
    python3 examples/abduction/make_abduction_mot.py   (writes next to this script)"""
import math
import os

rows = []
for i in range(-10, 321):
    t = i / 100.0
    s = min(max(t / 3.0, 0.0), 1.0)
    rows.append((t, 90.0 * (1.0 - math.cos(math.pi * s)) / 2.0))
out = os.path.join(os.path.dirname(os.path.abspath(__file__)), "abduction.mot")
with open(out, "w") as f:
    f.write("Coordinates\nversion=1\nnRows=%d\nnColumns=2\ninDegrees=yes\n" % len(rows))
    f.write("Glenohumeral elevation (Wu model shoulder_ele) 0 -> 90 deg in 3 s, cosine ramp; written by\n")
    f.write("examples/abduction/make_abduction_mot.py\nendheader\ntime\tshoulder_ele\n")
    for t, e in rows:
        f.write("%.2f\t%.6f\n" % (t, e))
