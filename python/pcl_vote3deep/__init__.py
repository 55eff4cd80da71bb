"""Vote3Deep 3D object detection on LiDAR point clouds, from numpy.

    import numpy as np
    import pcl_vote3deep as v3d

    points = v3d.load_cloud("scan.bin")        # N x 4 float32: x, y, z, intensity
    detector = v3d.Detector()                  # the bundled car, pedestrian and cyclist models
    boxes = detector.detect(points)            # numpy structured array, one row per detection
    dicts = detector.detect(points, as_dict=True)  # the dicts of `vote3deep_detect --format json`

Clouds are in the sensor frame (x forward, y left, z up, metres) with intensities on the
models' scale (KITTI reflectance, 0-1) unless ``intensity_scale`` says otherwise (255, 65535 or
"auto").  The fields of a detection are those of the detections JSON files the C++ apps write
(``class_name``, ``score``, ``orientation_bin``, ``box`` with ``bottom_center``, ``length``,
``width``, ``height``, ``yaw``): the dicts are that JSON parsed, the structured array the same
values with ``box`` flattened (``box_bottom_center`` is a 3-vector).  docs/python.md.
"""

import json

import numpy as np

from . import _core
from ._core import IoError, ModelFileError

__all__ = [
    "Detector",
    "IoError",
    "ModelFileError",
    "bundled_model_directory",
    "cell_features",
    "detections_to_array",
    "evaluate",
    "load_cloud",
    "to_points",
]


def bundled_model_directory():
    """The folder of the bundled models (as the C++ bundledModelDirectory())."""
    return _core.bundled_model_directory()


def load_cloud(path):
    """A .bin, .pcd or .ply file as an N x 4 float32 array (x, y, z, intensity), read by the
    library's own readers (non-finite points dropped).  Raises IoError naming the file."""
    return _core.load_cloud(str(path))


def to_points(points):
    """An N x 4 float32 array of x, y, z, intensity from an N x 4 array of any real type or a
    structured array with fields x, y, z and intensity.  Raises ValueError otherwise."""
    a = np.asarray(points)
    if a.dtype.names is not None:
        missing = [f for f in ("x", "y", "z", "intensity") if f not in a.dtype.names]
        if missing:
            raise ValueError(
                "points: the structured array has no field(s) %s (it has %s)"
                % (", ".join(missing), ", ".join(a.dtype.names))
            )
        a = a.reshape(-1)
        return np.ascontiguousarray(
            np.stack([a[f].astype(np.float32) for f in ("x", "y", "z", "intensity")], axis=1)
        )
    if a.ndim != 2 or a.shape[1] != 4:
        raise ValueError(
            "points: expected an N x 4 array (x, y, z, intensity) or a structured array with "
            "x, y, z, intensity; got shape %s" % (a.shape,)
        )
    if not np.issubdtype(a.dtype, np.number) or np.issubdtype(a.dtype, np.complexfloating):
        raise ValueError("points: expected real numbers, got dtype %s" % a.dtype)
    return np.ascontiguousarray(a, dtype=np.float32)


def _crop(crop):
    if crop is None:
        return None
    c = [float(v) for v in crop]
    if len(c) != 6:
        raise ValueError("crop: expected (xmin, ymin, zmin, xmax, ymax, zmax), got %d values" % len(c))
    return c


def _flat_fields(prefix, value):
    """(name, value) pairs of a detection dict, nested dicts flattened with '_'."""
    for key, v in value.items():
        name = prefix + key
        if isinstance(v, dict):
            yield from _flat_fields(name + "_", v)
        else:
            yield name, v


def _field_dtype(value):
    if isinstance(value, str):
        return "U32"
    if isinstance(value, bool):
        return "?"
    if isinstance(value, int):
        return "<i4"
    if isinstance(value, float):
        return "<f4"
    if isinstance(value, list):
        return ("<f4", (len(value),))
    raise TypeError("detection field of type %s" % type(value).__name__)


def detections_to_array(detections):
    """Detection dicts (Detector.detect(..., as_dict=True), or a detections file's
    "detections") as a numpy structured array: one row per detection, the fields of the dicts
    in their order (the file's: alphabetical) with the box's flattened (box_bottom_center,
    box_height, box_length, box_width, box_yaw, class_name, orientation_bin, score);
    numbers as float32 (the library's floats exactly) and int32."""
    if not detections:
        template = Detector._empty_detection()
    else:
        template = detections[0]
    dtype = np.dtype([(n, _field_dtype(v)) for n, v in _flat_fields("", template)])
    rows = [tuple(v for _, v in _flat_fields("", d)) for d in detections]
    return np.array(rows, dtype=dtype)


class Detector:
    """Vote3DeepDetector<pcl::PointXYZI> with the models' own settings, as vote3deep_detect runs
    it.

    models: None for the bundled models, or a model file, a folder of *.v3dmodel files (one per
    class), or a list of them.  classes: only these classes' models (None: all).
    intensity_scale: the clouds' full intensity scale (1, 255, 65535) or "auto" (None: the
    library's default).  threshold: one score threshold for every class (None: each model's).
    orientations: orientation bins (0: the models').  crop: (xmin, ymin, zmin, xmax, ymax, zmax)
    in metres (None: the library's default).  threads: 0 for OpenMP's default.
    """

    def __init__(self, models=None, classes=None, intensity_scale=None, threshold=None,
                 orientations=0, crop=None, threads=0):
        if models is None:
            paths = []
        elif isinstance(models, (str, bytes)) or hasattr(models, "__fspath__"):
            paths = [str(models)]
        else:
            paths = [str(m) for m in models]
        if intensity_scale == "auto":
            intensity_scale = _core.AUTO_INTENSITY_SCALE
        self._core = _core.Detector(
            paths,
            list(classes) if classes is not None else [],
            None if intensity_scale is None else float(intensity_scale),
            None if threshold is None else float(threshold),
            int(orientations),
            _crop(crop),
            int(threads),
        )

    @property
    def classes(self):
        """The classes of the loaded models, in the order they run."""
        return list(self._core.classes)

    @property
    def orientations(self):
        """The number of orientation bins the detector runs."""
        return self._core.orientations

    @property
    def intensity_scale(self):
        """The clouds' full intensity scale (0: "auto")."""
        return self._core.intensity_scale

    def threshold(self, class_name):
        """The score threshold of a class."""
        return self._core.threshold(class_name)

    def detect_frame(self, points, frame=""):
        """The detections file of one cloud as a dict ({"frame", "axes", "detections"}), the
        JSON `vote3deep_detect --format json` writes for it, parsed."""
        return json.loads(self._core.detect_json(to_points(points), str(frame)))

    def detect(self, points, as_dict=False):
        """The detections of one cloud (N x 4 or structured x, y, z, intensity): a structured
        array (detections_to_array), or with as_dict the list of detection dicts."""
        detections = self.detect_frame(points)["detections"]
        return detections if as_dict else detections_to_array(detections)

    @staticmethod
    def _empty_detection():
        # The field layout of a detection, from the library's own JSON of one: an empty result
        # still gets the array's fields.
        return json.loads(_core.example_detection_json())["detections"][0]


def cell_features(points, cell_size=0.2, yaw=0.0, crop=None, centroid=False):
    """The paper's six features of every occupied cell (VoxelFeatureEstimation): a structured
    array with the fields of the VoxelFeature point type (x, y, z, occupancy, intensity_mean,
    intensity_variance, c_linear, c_planar, c_scatter), ascending cell order, located at the
    cell centre (or the centroid of its points) in the grid frame rotated by yaw; what
    vote3deep_features writes as PCD."""
    table = _core.cell_features(to_points(points), float(cell_size), float(yaw), _crop(crop),
                                bool(centroid))
    dtype = np.dtype([(n, "<f4") for n in _core.feature_field_names()])
    return np.ascontiguousarray(table).view(dtype).reshape(-1)


def evaluate(labels, results, split=None, metric="all", loose=False, bootstrap=0, seed=1):
    """KITTI AP of a results folder (<id>.txt result lines with scores) against a label folder,
    as vote3deep_eval computes it: the dict of its --json output ({"image", "bev", "3d",
    "aos"} -> {"car", ...} -> {"easy", "moderate", "hard"} -> {"AP_11", "AP_40", ...}, None
    where undefined).  split: a file of frame ids (default: every label file)."""
    text = _core.evaluate_folders(str(labels), str(results), "" if split is None else str(split),
                                  metric, bool(loose), int(bootstrap), int(seed))
    return json.loads(text)
