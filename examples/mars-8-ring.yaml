# The largest formation of the paper's trade study, eight robots closed in a ring.
name: mars-8-ring
description: Eight robots in a ring of tethers on Mars, stiffer tethers
body: mars
tethers:
  topology: ring
  stiffness_n_m: 400
  damping_n_s_m: 8
  rest_length_m: 1.4
formation:
  robots: 8
