# Every live track predicted to header.stamp (one array per tracking.output_interval_s
# of image time, or per detection used when it is 0).
std_msgs/Header header
TargetTrack[] tracks
