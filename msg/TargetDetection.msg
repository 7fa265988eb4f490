# One target in an image: pixel with origin top-left, u right, v down.
int64 target_id
float64 u_px
float64 v_px
# The pod's laser range to this target along the line of sight, m; 0 when it was not
# ranged. (Bags of the definition without it are still read, as not ranged.)
float64 range_m
