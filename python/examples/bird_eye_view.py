"""bird_eye_view.py [CLOUD [PNG]]: the bundled models on one cloud, drawn from above with
matplotlib -- the example of docs/python.md (its snippets are this file's text; the test
python_bindings runs it).  Default: the bundled frame 002155, written to bird_eye_view.png."""

import os
import sys

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt
import numpy as np

import pcl_vote3deep as v3d

here = os.path.dirname(os.path.abspath(__file__))
cloud_path = sys.argv[1] if len(sys.argv) > 1 and sys.argv[1] else os.path.join(
    here, "..", "..", "data", "kitti_sample", "velodyne", "002155.bin")
png_path = sys.argv[2] if len(sys.argv) > 2 else "bird_eye_view.png"

# Load a cloud and detect: an N x 4 float32 array (x, y, z, intensity) in, a structured array out.
points = v3d.load_cloud(cloud_path)
detector = v3d.Detector()  # the bundled car, pedestrian and cyclist models
boxes = detector.detect(points)
print(len(points), "points,", len(boxes), "detections")
# The bundled models report everything scoring above -1 (for precision-recall curves); keep the
# confident ones, best first.
boxes = np.sort(boxes[boxes["score"] > 0], order="score")[::-1]
for b in boxes:
    print(b["class_name"], round(float(b["score"]), 2), b["box_bottom_center"].round(1))


# A box's footprint corners: the bottom centre, length along the heading (yaw), width across.
def footprint(b):
    c, s = np.cos(b["box_yaw"]), np.sin(b["box_yaw"])
    half = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1], [1, 1]]) * [b["box_length"] / 2,
                                                                     b["box_width"] / 2]
    return b["box_bottom_center"][:2] + half @ np.array([[c, s], [-s, c]])


# Draw the points from above (x forward = up in the picture, y left = left) and the boxes.
colours = {"Car": "tab:red", "Pedestrian": "tab:green", "Cyclist": "tab:blue"}
fig, ax = plt.subplots(figsize=(7, 7))
near = (points[:, 0] > -10) & (points[:, 0] < 50) & (np.abs(points[:, 1]) < 30)
ax.scatter(-points[near, 1], points[near, 0], s=0.2, c=points[near, 3], cmap="gray_r")
for b in boxes:
    corners = footprint(b)
    ax.plot(-corners[:, 1], corners[:, 0], color=colours.get(b["class_name"], "k"), lw=1.5)
    ax.annotate("%s %.1f" % (b["class_name"], b["score"]), (-corners[0, 1], corners[0, 0]),
                fontsize=7, color=colours.get(b["class_name"], "k"))
ax.set_aspect("equal")
ax.set_xlabel("-y (m, right)")
ax.set_ylabel("x (m, forward)")
ax.set_title("pcl_vote3deep: %s" % os.path.basename(cloud_path))
fig.tight_layout()
fig.savefig(png_path, dpi=110)
print("wrote", png_path)
