# Reference hardware of the seed work (docs/formats.md): 640×512 IR camera with 15 µm
# pixels, pod zero azimuth pointing aft of the INS, sea surface = the EGM96 geoid.
# Every key is optional; missing keys take these values.
camera:
  width: 640
  height: 512
  pixel_pitch_mm: [0.015, 0.015]
  principal_point_px: [320, 256]
  distortion: [0, 0, 0, 0, 0]      # OpenCV k1, k2, p1, p2, k3
pod:
  pan_positive: ccw                 # ccw | cw, seen from above
  tilt_positive: up                 # up | down
  roll_positive: cw                 # cw | ccw about the optical axis seen from behind (three-axis gimbals)
install:                            # pod base → INS body (seageo calibrate writes this)
  heading_deg: 180.0
  pitch_deg: 0.0
  roll_deg: 0.0
surface:
  model: egm96                      # egm96 | ellipsoid | a GeographicLib geoid name
  offset_m: 0.0                     # tide / local datum above the geoid
atmosphere:
  refraction_k: 0.13                # line of sight bends by k x the Earth's curvature (0: straight)
ins:
  height_reference: ellipsoid       # ellipsoid | msl
  geoid: egm96                      # converts msl heights, whatever surface.model
time_matching:
  mode: interpolate                 # interpolate | nearest
  max_gap_s: 0.1                    # longest gap interpolated across (and extrapolated)
  nearest_window_s: 0.017           # mode nearest: the seed's half image period
  ins_offset_s: 0.0                 # added to INS stamps to put them on the image clock
  pod_offset_s: 0.0
klv:                                # what --klv applies on top of MISB ST 0601's conventions:
  heading_deg: 0.0                  # a producer's boresight error (calibrate --from-flight --klv)
  pitch_deg: 0.0
  roll_deg: 0.0
  ins_offset_s: 0.0                 # and its latencies
  pod_offset_s: 0.0
filter:                             # adaptive Kalman filter on the line of sight
  enabled: false
  model: constant_rate              # constant_rate | random_walk (the seed's)
  adaptive: true                    # Sage-Husa estimate of R from innovations
  adapt_process: true               # ... and of Q (R then runs low; see the README)
  window: 50                        # innovations per estimate (the seed used 5)
  initial_sigma_deg: 1.0
  measurement_sigma_deg: 0.05       # initial √R (fixed when not adaptive)
  process_sigma_deg: 0.5            # initial √Q: °/√s (random walk), °/s/√s (constant rate)
  min_sigma_deg: 0.001              # bounds of the adaptive √R and √Q
  max_sigma_deg: 5.0
  reset_gap_s: 1.0                  # restart after a gap in the measurements
sigmas:                             # 1σ input errors (seed Table 2.1)
  ins_horizontal_m: 0.02
  ins_horizontal_ppm: 1.0
  ins_height_m: 0.10
  ins_height_ppm: 1.0
  rtk_baseline_m: 10000.0           # distance to the RTK base the ppm terms apply to
  heading_deg: 0.04
  pitch_deg: 0.02
  roll_deg: 0.02
  pan_deg: 0.02
  tilt_deg: 0.02
  gimbal_roll_deg: 0.0              # a three-axis gimbal's roll (0: none)
  pixel_px: 1.0
  focal_mm: 0.0
  surface_m: 0.5                    # geoid model + tide
  install_deg: 0.1                  # used until a calibration gives install.sigma_deg
  refraction_k: 0.05                # of atmosphere.refraction_k (air-sea temperature, ducts)
  range_m: 1.0                      # of a detection's laser range (range_m), when it has one
tracking:                           # one track per target id on the sea (tracks.csv)
  enabled: true
  association: position             # or detector_id: the detector's ids are reliable
  velocity_walk_mps_per_sqrt_s: 0.01  # drift change: 0.1 m/s in 100 s (leeway, current)
  initial_speed_sigma_mps: 1.0      # drift 1σ per axis before the track has seen any
  gate_probability: 0.999           # innovations outside this χ²₂ gate are outliers
  restart_after_outliers: 10        # outliers in a row: the track starts again there
  delete_after_s: 120.0             # a track without detections this long is dropped
  confirm_hits: 3                   # a track is confirmed by 3 detections ...
  confirm_window: 5                 # ... within 5 images (else dropped, counted)
  clutter_per_image: 0.5            # position: false alarms expected per image
  max_detections_per_image: 100     # position: more in one image are located, not tracked
  max_sigma_m: 500.0                # position: a coasting track this uncertain is dropped
  output_interval_s: 1.0            # tracks.csv row spacing; 0 = a row per detection
  reorder_s: 0.5                    # detections put back in time order within this window (the live delay)
  health_window_s: 60.0             # the calibration's health check: the tracks' mean NIS over this
  health_nis_limit: 2.3             # warns beyond this (2 expected)
  correlated_ins: true              # INS position/attitude errors do not average out
  correlated_pod: false             # ... nor pan/tilt errors (true for a biased pod)
cot:                                # Cursor-on-Target out (tracks.cot.xml, convert --cot, the CotSender)
  platform_uid: seageo              # unique among the platforms a TAK Server federates; tracks: <uid>.T<id>
  callsign: SEAGEO                  # shown on the TAK map (tracks: SEAGEO T<id>)
  target_type: a-u-S                # unknown, sea surface
  platform_type: a-f-A              # friendly air (a ship: a-f-S)
  min_interval_s: 1.0               # at most one event per track (and for the platform) this often
coverage:                           # the area searched (coverage.geojson, .kml; the report; live: coverage topics)
  enabled: true
  detect_range_m: [0.0, 3000.0]     # ground ranges where a target can be seen (the footprint to the horizon is not searched)
  sample_s: 0.5                     # a footprint this often (lower it for a fast-scanning narrow lens)
  interval_s: 60.0                  # the area newly seen per interval
