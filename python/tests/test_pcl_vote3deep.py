"""Tests of the Python package pcl_vote3deep, run by ctest (python_bindings) against the build:
the same detections as vote3deep_detect --format json on the bundled frames, the same AP as
vote3deep_eval --json, the cell features against a plain numpy reference, and the errors."""

import glob
import json
import os
import shutil
import subprocess

import numpy as np
import pytest

import pcl_vote3deep as v3d

SOURCE = os.environ.get(
    "VOTE3DEEP_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", "..")
)
SAMPLE = os.path.join(SOURCE, "data", "kitti_sample")
FRAMES = sorted(glob.glob(os.path.join(SAMPLE, "velodyne", "*.bin")))


def app(name):
    path = os.environ.get("VOTE3DEEP_" + name.upper())
    if not path:
        pytest.skip("VOTE3DEEP_%s (the app's path) not set" % name.upper())
    return path


@pytest.fixture(scope="module")
def scratch():
    root = os.environ.get("VOTE3DEEP_TEST_SCRATCH")
    if not root:
        pytest.skip("VOTE3DEEP_TEST_SCRATCH not set")
    shutil.rmtree(root, ignore_errors=True)
    os.makedirs(root)
    return root


@pytest.fixture(scope="module")
def detector():
    return v3d.Detector()


@pytest.fixture(scope="module")
def app_json(scratch):
    """vote3deep_detect --format json on every bundled frame: {id: parsed file}."""
    out = os.path.join(scratch, "app_json")
    subprocess.run([app("detect"), *FRAMES, "--output", out, "--format", "json"], check=True,
                   stdout=subprocess.DEVNULL)
    files = sorted(glob.glob(os.path.join(out, "*.json")))
    assert len(files) == len(FRAMES)
    return {os.path.splitext(os.path.basename(f))[0]: json.load(open(f)) for f in files}


def test_bundled_models_load(detector):
    assert os.path.isfile(os.path.join(v3d.bundled_model_directory(), "car.v3dmodel"))
    assert detector.classes == ["Car", "Cyclist", "Pedestrian"]
    assert detector.orientations >= 1


def test_detections_match_the_app_on_every_bundled_frame(detector, app_json):
    assert len(FRAMES) >= 8
    total = 0
    for path in FRAMES:
        frame = os.path.splitext(os.path.basename(path))[0]
        mine = detector.detect_frame(v3d.load_cloud(path), frame=frame)
        assert mine == app_json[frame], frame
        total += len(mine["detections"])
    assert total > 0  # the comparison saw detections, not only empty frames


def test_structured_array_holds_the_dicts_values(detector):
    points = v3d.load_cloud(FRAMES[0])
    dicts = detector.detect(points, as_dict=True)
    boxes = detector.detect(points)
    assert len(boxes) == len(dicts) > 0
    # The detections file's keys, in its (alphabetical) order, the box's flattened.
    assert boxes.dtype.names == ("box_bottom_center", "box_height", "box_length", "box_width",
                                 "box_yaw", "class_name", "orientation_bin", "score")
    for row, d in zip(boxes, dicts):
        assert row["class_name"] == d["class_name"]
        assert row["score"] == np.float32(d["score"])
        assert row["orientation_bin"] == d["orientation_bin"]
        assert list(row["box_bottom_center"]) == [np.float32(v) for v in d["box"]["bottom_center"]]
        for k in ("length", "width", "height", "yaw"):
            assert row["box_" + k] == np.float32(d["box"][k])


def test_structured_and_float64_inputs_give_the_same_detections(detector):
    points = v3d.load_cloud(FRAMES[1])
    expected = detector.detect(points, as_dict=True)
    rec = np.zeros(len(points), dtype=[("x", "<f4"), ("y", "<f4"), ("z", "<f4"),
                                       ("ring", "<u2"), ("intensity", "<f4")])
    for i, f in enumerate(("x", "y", "z")):
        rec[f] = points[:, i]
    rec["intensity"] = points[:, 3]
    assert detector.detect(rec, as_dict=True) == expected
    assert detector.detect(points.astype(np.float64), as_dict=True) == expected


def test_empty_cloud_gives_an_empty_array_with_the_fields(detector):
    boxes = detector.detect(np.zeros((0, 4), np.float32))
    assert len(boxes) == 0
    assert "box_yaw" in boxes.dtype.names


def test_options_reach_the_detector():
    d = v3d.Detector(models=os.path.join(v3d.bundled_model_directory(), "car.v3dmodel"),
                     threshold=-1.0, orientations=4)
    assert d.classes == ["Car"]
    assert d.threshold("Car") == -1.0
    assert d.orientations == 4
    only = v3d.Detector(classes=["Pedestrian"])
    assert only.classes == ["Pedestrian"]
    points = v3d.load_cloud(FRAMES[0])
    low = d.detect(points)
    assert len(low) > len(v3d.Detector(classes=["Car"]).detect(points))
    assert set(low["class_name"]) == {"Car"}


def test_models_from_a_file_a_folder_or_a_run_folder(scratch):
    car = os.path.join(v3d.bundled_model_directory(), "car.v3dmodel")
    run = os.path.join(scratch, "run_folder")
    os.makedirs(run)
    for name in ("best.v3dmodel", "last.v3dmodel"):  # two models of a class: the best is taken
        shutil.copy(car, os.path.join(run, name))
    assert v3d.Detector(models=run).classes == ["Car"]
    assert v3d.Detector(models=[car, os.path.join(v3d.bundled_model_directory(),
                                                   "cyclist.v3dmodel")]).classes == ["Car", "Cyclist"]
    os.remove(os.path.join(run, "best.v3dmodel"))
    with pytest.raises(ValueError, match="two models for class Car|Car"):
        v3d.Detector(models=[run, car])


def test_intensity_scale_reaches_the_detector(detector):
    # Scaled by 256 (exact in float), a cloud on scale 256 maps back to the same intensities.
    points = v3d.load_cloud(FRAMES[0])
    scaled = points.copy()
    scaled[:, 3] *= 256.0
    d256 = v3d.Detector(intensity_scale=256)
    assert d256.intensity_scale == 256.0
    assert d256.detect(scaled, as_dict=True) == detector.detect(points, as_dict=True)
    with pytest.raises(RuntimeError, match="intensit"):
        v3d.Detector(intensity_scale=1).detect(scaled)


def test_bad_inputs_raise_clear_errors(detector):
    with pytest.raises(ValueError, match="N x 4"):
        detector.detect(np.zeros((10, 3), np.float32))
    with pytest.raises(ValueError, match="intensity"):
        detector.detect(np.zeros(3, dtype=[("x", "f4"), ("y", "f4"), ("z", "f4")]))
    with pytest.raises(v3d.IoError, match="no_such.bin"):
        v3d.load_cloud("no_such.bin")
    with pytest.raises(OSError, match="no_such_model"):
        v3d.Detector(models="no_such_model.v3dmodel")
    with pytest.raises(ValueError, match="crop"):
        v3d.Detector(crop=(0, 0, 0))


def reference_cell_features(points, s):
    """The six features of the paper, per occupied cell, written out with numpy (yaw 0)."""
    cells = {}
    for p in points.astype(np.float64):
        key = tuple(int(np.floor(c / np.float64(s))) for c in p[:3])
        cells.setdefault(key, []).append(p)
    rows = []
    for key in sorted(cells):
        pts = np.array(cells[key])
        r = pts[:, 3]
        q = pts[:, :3] - pts[:, :3].mean(axis=0)
        lin = pla = sca = 0.0
        if len(pts) >= 3:
            l3, l2, l1 = np.linalg.eigvalsh(q.T @ q / len(pts))
            if l1 > 0:
                lin, pla, sca = (l1 - l2) / l1, (l2 - l3) / l1, l3 / l1
        centre = [(k + 0.5) * s for k in key]
        rows.append(centre + [1.0, r.mean(), r.var(), lin, pla, sca])
    return np.array(rows)


def test_cell_features_against_a_reference():
    rng = np.random.default_rng(7)
    for trial in range(5):
        n = int(rng.integers(1, 400))
        pts = np.column_stack([rng.uniform(-1.5, 1.5, (n, 3)), rng.uniform(0, 1, n)])
        pts = pts.astype(np.float32)
        cells = v3d.cell_features(pts, cell_size=0.5)
        assert cells.dtype.names == ("x", "y", "z", "occupancy", "intensity_mean",
                                     "intensity_variance", "c_linear", "c_planar", "c_scatter")
        ref = reference_cell_features(pts, np.float32(0.5))
        got = np.column_stack([cells[f] for f in cells.dtype.names])
        assert got.shape == ref.shape, trial
        np.testing.assert_allclose(got, ref, rtol=1e-4, atol=1e-5)


def read_binary_pcd(path):
    """A binary PCD file as a structured array (the header's FIELDS, SIZE, TYPE, COUNT)."""
    with open(path, "rb") as f:
        data = f.read()
    header = {}
    pos = 0
    while True:
        end = data.index(b"\n", pos)
        words = data[pos:end].decode().split()
        pos = end + 1
        if words and not words[0].startswith("#"):
            header[words[0]] = words[1:]
            if words[0] == "DATA":
                break
    assert header["DATA"] == ["binary"], header["DATA"]
    kinds = {("F", "4"): "<f4", ("F", "8"): "<f8", ("U", "1"): "u1", ("U", "4"): "<u4",
             ("I", "4"): "<i4"}
    dtype = np.dtype([(n, kinds[(t, sz)]) if c == "1" else (n, kinds[(t, sz)], (int(c),))
                      for n, sz, t, c in zip(header["FIELDS"], header["SIZE"], header["TYPE"],
                                             header["COUNT"])])
    count = int(header["POINTS"][0])
    return np.frombuffer(data, dtype=dtype, count=count, offset=pos)


def test_cell_features_of_a_frame_match_the_app(scratch):
    out = os.path.join(scratch, "features.pcd")
    for centroid, extra in ((False, []), (True, ["--centroids"])):
        subprocess.run([app("features"), FRAMES[0], "-o", out, "--yaw", "0.5", *extra],
                       check=True, stdout=subprocess.DEVNULL)
        ref = read_binary_pcd(out)
        cells = v3d.cell_features(v3d.load_cloud(FRAMES[0]), yaw=0.5, centroid=centroid)
        assert len(cells) == len(ref) > 1000
        for f in cells.dtype.names:
            np.testing.assert_array_equal(cells[f], ref[f], err_msg=f)


def test_ap_matches_the_app(scratch):
    results = os.path.join(scratch, "kitti_results")
    subprocess.run([app("detect"), os.path.join(SAMPLE, "velodyne"), "--output", results,
                    "--calib", os.path.join(SAMPLE, "calib")], check=True,
                   stdout=subprocess.DEVNULL)
    labels = os.path.join(SAMPLE, "label_2")
    report = os.path.join(scratch, "eval.json")
    subprocess.run([app("eval"), results, "--labels", labels, "--metric", "all", "--json",
                    report], check=True, stdout=subprocess.DEVNULL)
    mine = v3d.evaluate(labels, results, metric="all")
    assert mine == json.load(open(report))
    assert mine["image"]["car"]["moderate"]["AP_11"] > 0
    val = v3d.evaluate(labels, results, split=os.path.join(SAMPLE, "ImageSets", "val.txt"),
                       metric="bev")
    assert set(val) == {"bev"}
    with pytest.raises(ValueError, match="metric"):
        v3d.evaluate(labels, results, metric="nope")
    with pytest.raises(v3d.IoError, match="no_such_folder"):
        v3d.evaluate("no_such_folder", results)


def test_bird_eye_view_example_runs(scratch):
    pytest.importorskip("matplotlib")
    png = os.path.join(scratch, "bev.png")
    script = os.path.join(SOURCE, "python", "examples", "bird_eye_view.py")
    r = subprocess.run([__import__("sys").executable, script, FRAMES[0], png],
                       capture_output=True, text=True, check=True)
    n = len(v3d.Detector().detect(v3d.load_cloud(FRAMES[0])))
    assert ("%d detections" % n) in r.stdout
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_readme_snippet_runs():
    r = subprocess.run([__import__("sys").executable,
                        os.path.join(SOURCE, "python", "examples", "readme.py")],
                       cwd=SOURCE, capture_output=True, text=True, check=True)
    assert "Pedestrian" in r.stdout
