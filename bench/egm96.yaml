# Layered over the flight's config by bench/run_benchmarks.sh: the same run with the
# sea surface on the EGM96 geoid (PROJ's egm96_15.gtx) instead of the ellipsoid.
surface: {model: egm96}
