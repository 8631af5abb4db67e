# A variant of the built-in ab mode (docs/systems.md, "Variants of orb and ab"): the flow path's
# own KLT kernel instead of OpenCV's calcOpticalFlowPyrLK, about 2.5x faster per pass
# (docs/performance.md). Judge it beside the default over several seeds, e.g.
#   abslam stress scenarios/high-speed-bumps-snowy-day.yaml --amplitudes 1 --seeds 5 \
#       --systems ab,ab-own-kernel
name: ab-own-kernel
description: ab with the flow path's own KLT kernel
builtin: ab
settings:
  Flow.opencvKlt: 0
