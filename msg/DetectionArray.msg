# The detector's output for one image; header.stamp is the image time.
std_msgs/Header header
int64 frame
TargetDetection[] detections
