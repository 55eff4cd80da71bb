# One object found by Vote3DeepDetector, in the frame of the input cloud (the sensor frame:
# x forward, y left, z up).
string class_name                # the model's class: Car, Pedestrian, Cyclist, ...
float32 score                    # the network's output at the detection cell
geometry_msgs/Point center       # centre of the box (m), half its height above its bottom face
geometry_msgs/Vector3 size       # length (along the heading), width, height (m)
float64 yaw                      # heading about z (rad; 0 = +x, counter-clockwise positive)
int32 orientation_bin            # the orientation bin the detection came from
