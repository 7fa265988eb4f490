# A flight to calibrate from (docs/cli.md "calibrate --from-flight"): drifting_search's
# orbit and wobble over its five drifting targets, the pod slewing +-15 deg at 10 deg/s
# across them, with latencies (30 ms INS, 10 ms pod) and an installation error
# (0.3, 0.1, -0.1 deg) that its configuration does not know. No INS attitude bias: for a
# level platform a bias and the installation are one rotation.
seed: 28
start_stamp: "2023-05-01 03:00:00"
duration_s: 300
origin: {lat_deg: 38.86, lon_deg: 121.64}
platform:
  path: orbit
  height_m: 300
  speed_mps: 30
  radius_m: 1500
  wobble: {heading_deg: 0.5, pitch_deg: 0.8, roll_deg: 1.5, period_s: 9}
pod:
  mode: scan
  track_target: 1
  scan_rate_dps: 10
  scan_half_width_deg: 15
  focal_mm: 25
targets:                                 # offsets from the origin at t = 0, metres
  - {id: 1, north_m: 300, east_m: 200}                                               # life raft, static
  - {id: 2, north_m: 330, east_m: 150, velocity_north_mps: 0.1}                      # person, slow leeway
  - {id: 3, north_m: 250, east_m: 140, velocity_east_mps: 0.3}                       # person
  - {id: 4, north_m: 380, east_m: 300, velocity_north_mps: -0.42, velocity_east_mps: -0.42}  # dinghy, 0.6 m/s
  - {id: 5, north_m: 150, east_m: 230, velocity_north_mps: 1.0}                      # boat adrift, 1 m/s
rates: {ins_hz: 50, pod_hz: 50, image_hz: 30, jitter_s: 0.001}
noise:                                   # white only
  heading: {white_deg: 0.01}
  pitch: {white_deg: 0.01}
  roll: {white_deg: 0.01}
  pan: {white_deg: 0.02}
  tilt: {white_deg: 0.02}
  position_m: 0.02
  height_m: 0.10
  pixel_px: 1.0
install_misalignment_deg: [0.3, 0.1, -0.1]
latency_s: {ins: 0.030, pod: 0.010, known: false}     # config.yaml does not compensate them
dropouts: {ins: 0.0, pod: 0.0, detection: 0.05}
config:
  camera: {width: 640, height: 512, pixel_pitch_mm: [0.015, 0.015]}
  install: {heading_deg: 180.0, pitch_deg: 0.0, roll_deg: 0.0}
  surface: {model: egm96, offset_m: 0.0}
  sigmas: {heading_deg: 0.01, pitch_deg: 0.01, roll_deg: 0.01, install_deg: 0.3}
  tracking: {correlated_ins: false, correlated_pod: false}
