# Pod turret angles in the pod's own sign convention (pod.pan_positive,
# pod.tilt_positive) and the zoom lens focal length.
std_msgs/Header header
float64 pan_deg
float64 tilt_deg
float64 focal_mm
# A three-axis gimbal's roll about the optical axis (pod.roll_positive); 0 for a
# two-axis pod. (Bags of the definition without it are still read, as roll 0.)
float64 roll_deg
