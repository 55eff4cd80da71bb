# The detections of one input cloud; the header is the cloud's (frame_id, stamp).
std_msgs/Header header
Detection[] detections
