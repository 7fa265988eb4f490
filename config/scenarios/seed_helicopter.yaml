# Matches the seed work's experiments: a helicopter at 150–300 m over the sea off
# Dalian, a 640×512 IR camera with 15 µm pixels on a zoom lens (25–150 mm), targets
# within 3 km, the accuracies of its Table 2.1, a pod that tracks one target.
seed: 2023
start_stamp: "2023-05-01 02:00:00"
duration_s: 120
origin: {lat_deg: 38.86, lon_deg: 121.64}
platform:
  path: orbit
  height_m: 200
  speed_mps: 25
  radius_m: 1500
  wobble: {heading_deg: 0.5, pitch_deg: 0.8, roll_deg: 1.5, period_s: 9}
pod:
  mode: track
  track_target: 1
  focal_mm: 35
targets:                                 # offsets from the origin at t = 0, metres
  - {id: 1, north_m: 300, east_m: 200}                                     # life raft
  - {id: 2, north_m: 360, east_m: 130, velocity_north_mps: 0.6, velocity_east_mps: 0.3}  # drifting person
  - {id: 3, north_m: 230, east_m: 280}
  - {id: 4, north_m: 420, east_m: 260, velocity_east_mps: -0.5}            # drifting boat
rates: {ins_hz: 50, pod_hz: 50, image_hz: 30, jitter_s: 0.001}
noise:                                   # seed Table 2.1 (1σ, white)
  heading: {white_deg: 0.04}
  pitch: {white_deg: 0.02}
  roll: {white_deg: 0.02}
  pan: {white_deg: 0.02}
  tilt: {white_deg: 0.02}
  position_m: 0.02
  height_m: 0.10
  pixel_px: 1.0
install_misalignment_deg: [0, 0, 0]
# The errors its configuration budgets as common to the flight (installation 0.02°,
# surface 0.5 m, k 0.05), drawn once: its ellipses are then tested, not just wide.
draw_budgeted_errors: true
latency_s: {ins: 0.0, pod: 0.0}
dropouts: {ins: 0.0, pod: 0.0, detection: 0.0}
config:
  camera: {width: 640, height: 512, pixel_pitch_mm: [0.015, 0.015]}
  install: {heading_deg: 180.0, pitch_deg: 0.0, roll_deg: 0.0}
  surface: {model: egm96, offset_m: 0.0}
  sigmas: {install_deg: 0.02}
  # This flight's INS errors are white (Table 2.1 drawn anew for every sample), so the
  # tracks may average them; a real INS's attitude errors are biases (the default).
  tracking: {correlated_ins: false}
