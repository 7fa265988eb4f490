# A short seed-like flight for the CLI tests: 20 s, three targets, one drifting,
# Table 2.1 noise, INS latency compensated by the written config.
seed: 7
start_stamp: "2023-05-01 02:00:00"
duration_s: 20
origin: {lat_deg: 38.86, lon_deg: 121.64}
platform: {path: orbit, height_m: 180, speed_mps: 25, radius_m: 1500}
pod: {mode: track, track_target: 1, focal_mm: 50}
targets:
  - {id: 1, north_m: 0, east_m: 0}
  - {id: 2, north_m: 150, east_m: -100, velocity_north_mps: 0.6}
  - {id: 3, north_m: -120, east_m: 160}
latency_s: {ins: 0.02, pod: 0.0}
config:
  surface: {model: egm96}
