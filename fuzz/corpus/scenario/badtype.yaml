name: bad
road:
  bumps:
    - {at_m: 1, height_m: x}
