intrinsics: [a, 2, 3]
rate_hz: {x: 1}
