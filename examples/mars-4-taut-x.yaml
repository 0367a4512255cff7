# The paper's four robots with a stiff, pretensioned X: 1 m tethers between robots 1.06 m from
# the hub, 200 N/m. Pretension pulls every anchor towards the hub even when nobody slips, and
# hooks that hold only downward loads cannot take the sideways pull (docs/formation-failure.md).
# The positions are the paper's square, given explicitly: left out, the formation would be laid
# out closer together, with every tether slack. Taut from the start, every tether pulls its
# robot as it takes off, and the planner's hops model no tether pull: the planner finds no hop
# it may take (a tether would go taut in flight).
name: mars-4-taut-x
description: The paper's 4 robots with a stiff pretensioned X of tethers on Mars
body: mars
tethers:
  topology: star
  stiffness_n_m: 200
  damping_n_s_m: 5
  rest_length_m: 1.0
  max_length_m: 2.5
formation:
  robots: 4
  positions_m: [[1.5, 0, 1.5], [1.5, 0, 0], [0, 0, 1.5], [0, 0, 0]]
