# The built-in ab mode over three draws of its RANSAC seed (Tracking.seed 0, 1, 2; docs/systems.md,
# "Variants of orb and ab"). A shaken run is chaotic, so one run is one draw; with
#   abslam stress scenarios/high-speed-bumps-snowy-day.yaml --amplitudes 1 --seeds 5 \
#       --systems ab-draws,orb-draws --success-completion 0.95 --success-ate 1
# each system's `runs ok` counts fifteen draws of the drive.
name: ab-draws
description: ab over three draws of its RANSAC seed
builtin: ab
repeats: 3
