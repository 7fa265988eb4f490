# Written by seageo simulate: the nominal configuration to process this flight with.
camera:
  width: 640
  height: 512
  pixel_pitch_mm: [0.015, 0.015]
  principal_point_px: [320, 256]
  distortion: [0, 0, 0, 0, 0]
pod:
  pan_positive: ccw
  tilt_positive: up
install:
  heading_deg: 180
  pitch_deg: 0
  roll_deg: 0
surface:
  model: egm96
  offset_m: 0
ins:
  height_reference: ellipsoid
time_matching:
  mode: interpolate
  max_gap_s: 0.1
  nearest_window_s: 0.017
  ins_offset_s: 0
  pod_offset_s: 0
filter:
  enabled: false
  model: constant_rate
  adaptive: true
  adapt_process: true
  window: 50
  initial_sigma_deg: 1
  measurement_sigma_deg: 0.05
  process_sigma_deg: 0.5
  min_sigma_deg: 0.001
  max_sigma_deg: 5
  reset_gap_s: 1
sigmas:
  ins_horizontal_m: 0.02
  ins_horizontal_ppm: 1
  ins_height_m: 0.1
  ins_height_ppm: 1
  rtk_baseline_m: 10000
  heading_deg: 0.04
  pitch_deg: 0.02
  roll_deg: 0.02
  pan_deg: 0.02
  tilt_deg: 0.02
  pixel_px: 1
  focal_mm: 0
  surface_m: 0.5
  install_deg: 0.02
