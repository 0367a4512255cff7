# Three robots on Phobos, where g is 0.0058 m/s^2 and a careless hop escapes: gravity is
# inverse-square (GM, radius) rather than uniform. A realistic HTP/kerosene engine (260 s).
name: phobos-3
description: Three robots on a Phobos scarp with a 260 s engine
body: phobos
robot:
  thruster:
    thrust_max_n: 4.0
    isp_s: 260
formation:
  robots: 3
  positions_m:
    - [1.5, 0.0, 1.5]
    - [0.0, 0.0, 1.5]
    - [0.75, 0.0, 0.0]
