# INS solution (docs/frames.md): WGS-84 position and the attitude of the body frame
# (x right, y forward, z up). Heading clockwise from true north, pitch nose-up,
# roll right-wing-down; degrees.
std_msgs/Header header
float64 lat_deg
float64 lon_deg
float64 height_m        # per ins.height_reference (ellipsoid or msl)
float64 heading_deg
float64 pitch_deg
float64 roll_deg
