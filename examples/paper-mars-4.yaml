# The paper's nominal system (Kalita & Thangavelautham): four 3 kg, 0.3 m SphereX robots in an
# "X" of spring tethers on a vertical Martian cliff. Every value here is also a default; the
# file spells them out so the scenario can be read, and edited, on its own.
name: paper-mars-4
description: The paper's 4 SphereX robots in an X of tethers on a Martian cliff
body: mars
robot:
  mass_kg: 3.0          # Table I
  diameter_m: 0.3
  propellant_kg: 1.0    # "1 kg of propellant available for each robot"
  thruster:
    thrust_max_n: 15.99 # calibrated: 1.27 m in 1.5 s on 5 g (docs/physics.md)
    isp_s: 340.2
microspines:
  tip_radius_m: [12.0e-6, 25.0e-6]
  shaft_diameter_m: [200.0e-6, 300.0e-6]
  loading_angle_deg: [3.5, 8.0]
  loading_angle_nominal_deg: 5.0
  friction: [0.15, 0.25]
  approach_angle_deg: [45.0, 65.0]
  capacity_n: [1.0, 2.0]
  capacity_mean_n: 1.5
tethers:
  topology: star
formation:
  robots: 4
  positions_m:
    - [1.5, 0.0, 1.5]
    - [1.5, 0.0, 0.0]
    - [0.0, 0.0, 1.5]
    - [0.0, 0.0, 0.0]
