"""The README's Python snippet (the test snippets_match_examples checks it is this text; the test
python_bindings runs it from the repository root)."""
import pcl_vote3deep as v3d
points = v3d.load_cloud("data/kitti_sample/velodyne/000000.bin")  # N x 4: x, y, z, intensity
boxes = v3d.Detector().detect(points)      # numpy structured array; as_dict=True: the JSON's dicts
print(boxes[["class_name", "score"]][:3], boxes["box_bottom_center"][:3])
