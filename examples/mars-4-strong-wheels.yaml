# The paper's four robots on Mars with reaction wheels of 0.1 N m instead of the default 0.02
# N m (the paper gives no figure). The hops of the default generated cliff bend round its
# relief within about a second; 0.02 N m turns the 3 kg sphere at 0.74 rad/s^2, too slowly for
# many of them, 0.1 N m at 3.7 rad/s^2: the 254 m climb is then planned and its simulation
# passes (docs/planner.md, "The default 300 m cliff").
name: mars-4-strong-wheels
description: The paper's 4 robots on Mars with 0.1 N m reaction wheels
body: mars
robot:
  wheels:
    torque_max_nm: 0.1
formation:
  robots: 4
