#!/usr/bin/env python3
"""Labelled objects of one class by range: count, LiDAR returns inside each label box (median and
quartiles) and the occluded share, for KITTI-layout folders (velodyne/, label_2/, calib/).

Usage: python3 scripts/objects_by_range.py CLASS DIR [DIR ...]
The table in docs/simulation.md ("Far cars labelled as KITTI labels them") was made with
  python3 scripts/objects_by_range.py Car build/training-data-r6/sim_val
  python3 scripts/objects_by_range.py Car build/training-data-r6/real_train build/training-data-r6/real_val
Plain Python (no numpy); a few seconds per frame.
"""
import array
import math
import os
import sys

BINS = [(0, 20), (20, 40), (40, 60), (60, float("inf"))]


def calibration(path):
    c = {}
    for line in open(path):
        if ":" in line:
            k, v = line.split(":", 1)
            c[k] = [float(x) for x in v.split()]
    tr = [c["Tr_velo_to_cam"][i * 4:i * 4 + 4] for i in range(3)]
    r0 = [c["R0_rect"][i * 3:i * 3 + 3] for i in range(3)]
    return tr, r0


def camera_points(velodyne, tr, r0):
    a = array.array("f")
    a.frombytes(open(velodyne, "rb").read())
    out = []
    for i in range(0, len(a) - 3, 4):
        x, y, z = a[i], a[i + 1], a[i + 2]
        if x < 0:
            continue  # behind the camera: no label there
        q = [tr[r][0] * x + tr[r][1] * y + tr[r][2] * z + tr[r][3] for r in range(3)]
        out.append(tuple(sum(r0[r][k] * q[k] for k in range(3)) for r in range(3)))
    return out


def returns_in_box(points, f):
    h, w, l = float(f[8]), float(f[9]), float(f[10])
    x, y, z, ry = float(f[11]), float(f[12]), float(f[13]), float(f[14])
    c, s = math.cos(ry), math.sin(ry)
    n = 0
    for px, py, pz in points:
        dx, dz = px - x, pz - z
        if abs(dx * c - dz * s) <= l / 2 and abs(dx * s + dz * c) <= w / 2 and y - h <= py <= y:
            n += 1
    return n, math.hypot(x, z), int(f[2])


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    cls, rows = sys.argv[1], []
    for d in sys.argv[2:]:
        for name in sorted(os.listdir(os.path.join(d, "label_2"))):
            fid = name[:-4]
            labels = [l.split() for l in open(os.path.join(d, "label_2", name))]
            labels = [f for f in labels if f and f[0] == cls]
            if not labels:
                continue
            tr, r0 = calibration(os.path.join(d, "calib", name))
            pts = camera_points(os.path.join(d, "velodyne", fid + ".bin"), tr, r0)
            rows += [returns_in_box(pts, f) for f in labels]
    print("| range | objects | returns, median [quartiles] | occluded |")
    print("|---|---:|---|---:|")
    for lo, hi in BINS:
        sel = [r for r in rows if lo <= r[1] < hi]
        n = sorted(r[0] for r in sel)
        name = "%d+ m" % lo if math.isinf(hi) else "%d–%d m" % (lo, hi)
        if not n:
            print("| %s | 0 | – | – |" % name)
            continue
        occ = 100.0 * sum(1 for r in sel if r[2] > 0) / len(sel)
        print("| %s | %d | %d [%d, %d] | %.0f %% |" % (name, len(n), n[len(n) // 2], n[len(n) // 4],
                                                    n[3 * len(n) // 4], occ))


if __name__ == "__main__":
    main()
