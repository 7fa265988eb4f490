# One target in an image: pixel with origin top-left, u right, v down.
int64 target_id
float64 u_px
float64 v_px
