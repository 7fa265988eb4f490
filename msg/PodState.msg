# Pod turret angles in the pod's own sign convention (pod.pan_positive,
# pod.tilt_positive) and the zoom lens focal length.
std_msgs/Header header
float64 pan_deg
float64 tilt_deg
float64 focal_mm
