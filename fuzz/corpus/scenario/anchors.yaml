name: [a, {b: c}]
&a x: *a
