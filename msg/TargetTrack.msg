# One target's track (docs/formats.md, tracks.csv): where the target is at the array's
# stamp, its drift, and how well both are known.
int64 target_id              # the track's id (association position: ours; detector_id: the detector's)
int64 detector_id            # the detector's id of its latest detection, -1 for none
float64 lat_deg
float64 lon_deg
float64 height_m             # ellipsoidal
float64 vel_east_mps
float64 vel_north_mps
float64 speed_mps
float64 course_deg           # direction of the drift, clockwise from north
float64 sigma_east_m         # position, the part that does not average out included
float64 sigma_north_m
float64 corr_east_north
float64 cep95_m
float64 sigma_vel_east_mps
float64 sigma_vel_north_mps
uint64 detections            # used since the track began
uint64 rejected              # outliers of the gate
uint64 restarts              # starts again after outliers in a row
time first_fix               # first detection of the current start
time last_fix                # latest detection used
