# An IR pod on a ship's mast 30 m above the sea, holding station, tracking a small
# boat within 2 km; streams with latency, jitter and dropouts; tide 0.4 m above the
# geoid; a 0.3° installation misalignment the processing does not know about.
seed: 5
start_stamp: "2023-08-01 10:00:00"
duration_s: 60
origin: {lat_deg: 38.90, lon_deg: 121.70}
platform:
  path: hover
  height_m: 39.5                # ellipsoidal: 30 m above a sea at N + tide ≈ 9.5 m
  course_deg: 120
  wobble: {heading_deg: 0.3, pitch_deg: 1.5, roll_deg: 3.0, period_s: 7}
pod: {mode: track, track_target: 1, focal_mm: 75}
targets:
  - {id: 1, north_m: 1200, east_m: 900, velocity_north_mps: -1.5, velocity_east_mps: 0.5}
  - {id: 2, north_m: 1150, east_m: 950}
rates: {ins_hz: 50, pod_hz: 50, image_hz: 30, jitter_s: 0.003}
latency_s: {ins: 0.030, pod: 0.010}
dropouts: {ins: 0.05, pod: 0.05, detection: 0.1}
install_misalignment_deg: [0.3, 0.0, 0.0]
config:
  surface: {model: egm96, offset_m: 0.4}
