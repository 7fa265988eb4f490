# A calibration flight: a straight pass at 150 m abeam of three surveyed buoys,
# tracking them in turn is not needed — the pod tracks buoy 1 while the others cross
# the image, and the pass sweeps the line of sight from ahead to astern in the INS
# frame. The pod is installed 0.5° / −0.3° / 0.2° off its nominal 180/0/0; the seed's
# Table 2.1 noise. `seageo calibrate` on this log should recover the installation.
seed: 99
start_stamp: "2023-05-02 03:00:00"
duration_s: 80
origin: {lat_deg: 38.86, lon_deg: 121.64}
platform: {path: line, height_m: 150, speed_mps: 40, course_deg: 0,
           wobble: {heading_deg: 2.0, pitch_deg: 1.0, roll_deg: 3.0, period_s: 10}}
pod: {mode: track, track_target: 1, focal_mm: 25}
targets:
  - {id: 1, north_m: 0, east_m: 900}
  - {id: 2, north_m: 120, east_m: 1000}
  - {id: 3, north_m: -100, east_m: 850}
install_misalignment_deg: [0.5, -0.3, 0.2]
config:
  surface: {model: egm96}
