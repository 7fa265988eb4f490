# The filtered line-of-sight attitude (AttitudeFilter, docs/cli.md): the camera frame
# (x right, y optical axis, z image-up) in ENU at the platform, in the Euler form of
# docs/frames.md; header.stamp on the image clock (pod stamp + pod offset).
std_msgs/Header header
float64 heading_deg
float64 pitch_deg
float64 roll_deg
float64[3] sigma_deg       # filter 1σ per axis
float64[3] measured_deg    # the unfiltered attitude this update measured
