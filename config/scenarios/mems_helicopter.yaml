# The seed-like helicopter orbit with MEMS-grade attitude sensors: 0.1° white noise
# on every angle at 50 Hz plus the seed's Table 2.1 accuracies as biases. The case for
# the line-of-sight filter (process it with filter.enabled: true).
seed: 21
start_stamp: "2023-05-01 02:00:00"
duration_s: 120
platform: {path: orbit, height_m: 200, speed_mps: 25, radius_m: 1500, wobble: {heading_deg: 0.5, pitch_deg: 0.8, roll_deg: 1.5, period_s: 9}}
pod: {mode: track, track_target: 1, focal_mm: 35}
targets:
  - {id: 1, north_m: 300, east_m: 200}
  - {id: 2, north_m: 360, east_m: 130}
  - {id: 3, north_m: 230, east_m: 280}
noise:
  heading: {white_deg: 0.1, bias_deg: 0.04}
  pitch: {white_deg: 0.1, bias_deg: 0.02}
  roll: {white_deg: 0.1, bias_deg: 0.02}
  pan: {white_deg: 0.1, bias_deg: 0.02}
  tilt: {white_deg: 0.1, bias_deg: 0.02}
config:
  surface: {model: egm96}
