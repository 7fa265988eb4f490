# A located detection (docs/formats.md results). status is one of the constants.
uint8 OK=0
uint8 NO_INTERSECTION=1
uint8 NO_POSE=2
uint8 INVALID_INPUT=3
int64 target_id
uint8 status
string detail            # why, when status is not OK; a note on a laser range when OK
float64 u_px
float64 v_px
float64 lat_deg
float64 lon_deg
float64 height_m         # ellipsoidal
float64 slant_range_m
float64 ground_range_m
float64 sigma_east_m
float64 sigma_north_m
float64 corr_east_north
float64 cep95_m
# The part of the east/north covariance that is the same for every frame and target
# (tracking.correlated_*): what the Tracker does not average away. m².
float64 correlated_var_east_m2
float64 correlated_cov_east_north_m2
float64 correlated_var_north_m2
# The sea the whole image would cover at this detection's scale (its pixel's ground area
# times the image's pixels), m²: with tracking.clutter_per_image, the clutter density here.
float64 image_area_m2
# With a laser range: the sea height the range implies against the configured surface
# (0 when they agree) and its 1σ (> 0), m; both 0 without one.
float64 range_sea_height_m
float64 range_sea_height_sigma_m
