# The seed's trial area (Dalian): sea surface from EGM96 (N ≈ +9.04 m there).
surface:
  model: egm96
  offset_m: 0.0
