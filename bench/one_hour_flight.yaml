# Benchmark flight (one hour at 30 Hz × 10 targets ≈ 1.1 M detections,
# ≈ 180 k INS + 180 k pod rows): an orbit around a cluster of ten targets that a
# 25 mm lens keeps in view the whole time.
seed: 3600
start_stamp: "2023-05-01 00:00:00"
duration_s: 3600
origin: {lat_deg: 38.86, lon_deg: 121.64}
platform: {path: orbit, height_m: 250, speed_mps: 30, radius_m: 1500}
pod: {mode: track, track_target: 1, focal_mm: 25}
targets:
  - {id: 1, north_m: 0, east_m: 0}
  - {id: 2, north_m: 60, east_m: 40}
  - {id: 3, north_m: -50, east_m: 70}
  - {id: 4, north_m: 80, east_m: -60}
  - {id: 5, north_m: -70, east_m: -40}
  - {id: 6, north_m: 20, east_m: 90}
  - {id: 7, north_m: -90, east_m: 10}
  - {id: 8, north_m: 100, east_m: 0}
  - {id: 9, north_m: 0, east_m: -100}
  - {id: 10, north_m: 40, east_m: -20, velocity_north_mps: 0.02}
config:
  surface: {model: ellipsoid}
