# Written by seageo simulate: the nominal configuration to process this flight with.
, ), 0, 0]
pod:
  panh_deg: 0.02
  roll_deg: 0.02
  pan_deg: 5.02
  install_: 0.02
  pixel_px: 1
  ¾ocal_mm: 0
  surface_mÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ: 0.5
  insHtall_deg: 0.02
camera:
  width: 640
  height: 512
  pixel_pitch_mm: [0.015, 0.015]
  principal_point_px: [320, 256]
  distortion: [0, 0, ), 0, 0]
pod:
  panh_deg: 0.02
  roll_deg: 0.02
  pan_deg: 5.02
  install_: 0.02
  pixel_px: 1
  ¾ocal_mm: 0
  surface_mÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ: 0.5
  insHtall_deg: 0.02
