#!/usr/bin/env python3
"""Heading errors of matched objects: KITTI result lines against KITTI labels.

For every moderate object of a class (KITTI's rules: 2D box height >= 25 px, occlusion <= 1,
truncation <= 0.3) the best-scoring detection of that class whose ground-plane centre (camera x,
z) lies within --max-distance m is its match; its heading error is the angle between the two
boxes' axes, rotation_y difference wrapped to [0, 90] deg (the detector reports axes: a half turn
is no error, and a box's BEV and 3D overlaps do not see it).  Prints the count matched, the
median, 90th percentile and a histogram of the errors (docs/results.md, "Every heading").

usage: heading_errors.py RESULTS_DIR LABEL_DIR [--class Cyclist] [--max-distance 1.0]
                         [--min-score S] [--split FILE]
"""
import argparse
import math
import os
import sys


def read_lines(path, fields):
    out = []
    if not os.path.exists(path):
        return out
    with open(path) as f:
        for n, line in enumerate(f, 1):
            parts = line.split()
            if not parts:
                continue
            if len(parts) < fields:
                sys.exit(f"{path}:{n}: {len(parts)} fields, expected at least {fields}")
            out.append(parts)
    return out


def moderate(p):
    top, bottom = float(p[5]), float(p[7])
    return bottom - top >= 25.0 and int(float(p[2])) <= 1 and float(p[1]) <= 0.3


def axis_error_deg(a, b):
    d = math.fmod(abs(a - b), math.pi)
    return math.degrees(min(d, math.pi - d))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results")
    ap.add_argument("labels")
    ap.add_argument("--class", dest="cls", default="Cyclist")
    ap.add_argument("--max-distance", type=float, default=1.0)
    ap.add_argument("--min-score", type=float, default=-math.inf)
    ap.add_argument("--split", help="file of frame ids (default: every label file)")
    ap.add_argument("--list", action="store_true", help="print each matched object")
    a = ap.parse_args()
    if a.split:
        ids = [l.strip() for l in open(a.split) if l.strip()]
    else:
        ids = sorted(f[:-4] for f in os.listdir(a.labels) if f.endswith(".txt"))
    errors, total = [], 0
    for i in ids:
        gts = [p for p in read_lines(os.path.join(a.labels, i + ".txt"), 15)
               if p[0] == a.cls and moderate(p)]
        dets = [p for p in read_lines(os.path.join(a.results, i + ".txt"), 16)
                if p[0] == a.cls and float(p[15]) >= a.min_score]
        for g in gts:
            total += 1
            gx, gz, gry = float(g[11]), float(g[13]), float(g[14])
            near = [d for d in dets
                    if math.hypot(float(d[11]) - gx, float(d[13]) - gz) <= a.max_distance]
            if near:
                best = max(near, key=lambda d: float(d[15]))
                errors.append(axis_error_deg(float(best[14]), gry))
                if a.list:
                    print(f"{i} range {math.hypot(gx, gz):5.1f} m, label rotation_y "
                          f"{math.degrees(gry):7.1f}, detection {math.degrees(float(best[14])):7.1f}"
                          f" (score {float(best[15]):.2f}): error {errors[-1]:4.1f} deg")
    errors.sort()
    n = len(errors)
    print(f"{a.cls}: {n} of {total} moderate objects matched (centre within {a.max_distance} m)")
    if not n:
        return
    q = lambda f: errors[min(n - 1, int(math.ceil(f * n)) - 1)]
    within = lambda t: sum(e <= t for e in errors)
    print(f"heading error (deg, axis): median {q(0.5):.1f}, 90th percentile {q(0.9):.1f}, "
          f"mean {sum(errors) / n:.1f}")
    print(f"within 10 deg {within(10)}, within 22.5 deg {within(22.5)}, over 45 deg "
          f"{n - within(45)} (of {n})")
    edges = [0, 5, 10, 20, 30, 45, 60, 75, 90.001]
    hist = [sum(lo <= e < hi for e in errors) for lo, hi in zip(edges, edges[1:])]
    print("histogram: " + ", ".join(f"[{lo:g},{min(hi, 90):g}) {c}" for lo, hi, c in
                                     zip(edges, edges[1:], hist)))


if __name__ == "__main__":
    main()
