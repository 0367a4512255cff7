# Six robots roped in a chain, like a party of alpinists, on a lunar crater wall.
name: moon-6-chain
description: Six robots in a chain of tethers on a lunar crater wall
body: moon
tethers:
  topology: chain
  rest_length_m: 1.4
  max_length_m: 3.0
formation:
  robots: 6
