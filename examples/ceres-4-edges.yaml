# An explicit tether network on Ceres: a hub for the lower pair and a direct line between the
# upper pair, each upper robot tied to the one below it. Nodes: 0 the hub, 1..4 the robots.
name: ceres-4-edges
description: Four robots on Ceres with an explicit tether network
body:
  name: ceres
  gravity_model: uniform   # hops of metres: uniform gravity is accurate enough here
microspines:
  count: 200
  capacity_mean_n: 1.4
tethers:
  topology: edges
  edges: [[0, 2], [0, 4], [1, 3], [1, 2], [3, 4]]
formation:
  robots: 4
