# A UAV at 1000 m flying a straight line while the pod scans ±25° in pan at 10°/s
# around a search area 3–5 km ahead; one target drifts; MEMS-grade attitude noise.
seed: 42
start_stamp: "2023-06-10 05:30:00"
duration_s: 90
origin: {lat_deg: 38.70, lon_deg: 121.90}
platform:
  path: line
  height_m: 1000
  speed_mps: 35
  course_deg: 45
  wobble: {heading_deg: 1.0, pitch_deg: 1.0, roll_deg: 2.0, period_s: 12}
pod: {mode: scan, track_target: 1, scan_rate_dps: 10, scan_half_width_deg: 25, focal_mm: 50}
targets:
  - {id: 1, north_m: 3500, east_m: 3500}
  - {id: 2, north_m: 3900, east_m: 3000, velocity_north_mps: 0.4, velocity_east_mps: 0.4}
  - {id: 3, north_m: 3000, east_m: 4200}
  - {id: 4, north_m: 4500, east_m: 3800}
noise:
  heading: {white_deg: 0.1, bias_deg: 0.05}
  pitch: {white_deg: 0.1, bias_deg: 0.02}
  roll: {white_deg: 0.1, bias_deg: -0.02}
  pan: {white_deg: 0.02}
  tilt: {white_deg: 0.02}
  position_m: 0.5
  height_m: 1.0
  pixel_px: 1.0
config:
  camera: {width: 640, height: 512, pixel_pitch_mm: [0.015, 0.015]}
  surface: {model: egm96}
  sigmas: {heading_deg: 0.11, pitch_deg: 0.1, roll_deg: 0.1, ins_horizontal_m: 0.5, ins_height_m: 1.0}
