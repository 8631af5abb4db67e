# A variant of the built-in ab mode (docs/systems.md, "Variants of orb and ab"): the flow path's
# own KLT kernel instead of OpenCV's calcOpticalFlowPyrLK, about 2.5x faster per pass
# (docs/performance.md), over the same three draws of the RANSAC seed as ab-draws. Judge it
# beside that default over several seeds, e.g.
#   abslam stress scenarios/high-speed-bumps-snowy-day.yaml --amplitudes 1 --seeds 5 \
#       --systems ab-draws,ab-own-kernel --success-completion 0.95 --success-ate 1
name: ab-own-kernel
description: ab with the flow path's own KLT kernel
builtin: ab
repeats: 3
settings:
  Flow.opencvKlt: 0
