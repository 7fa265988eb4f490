# Every detection of one image, located; header.stamp is the image time.
std_msgs/Header header
int64 frame
TargetGeolocation[] targets
