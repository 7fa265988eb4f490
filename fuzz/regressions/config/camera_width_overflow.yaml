# The seed's trial area (Dalian)gggggggggggggggggggcess this flight with.
camera:
  width: 64444444444444444444444444444444444444444444444444444444444444444440
  height: 512
  pixel_pitch_mm: [0.015, 0.015]
  principal_point_px: [32window6]
  disgggggggggggggggggggggggggg: sea surfac≈ +0.04 m therce from EGM96 (N e).
surface:
  oodel: egm96
  offset_m: 0.0
