# The sea on the bare WGS-84 ellipsoid (N = 0): the geometry of docs/frames.md's worked
# example and of the seed's printed answers. The default surface is EGM96; ignoring
# the geoid costs ~87 m at Dalian for a 150 m platform looking 3 km out. The seed's
# line of sight is straight: no refraction (k = 0, and no uncertainty in it).
surface:
  model: ellipsoid
  offset_m: 0.0
atmosphere:
  refraction_k: 0.0
sigmas:
  refraction_k: 0.0
