# The built-in orb mode over three draws of its RANSAC seed (Tracking.seed 0, 1, 2): the baseline
# beside ab-draws (docs/systems.md, "Variants of orb and ab").
name: orb-draws
description: orb over three draws of its RANSAC seed
builtin: orb
repeats: 3
