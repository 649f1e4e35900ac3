name: shu_collapse_3d
description: >
  Shu's (1977) inside-out collapse: a singular isothermal sphere at rest, rho = c_s^2 / (2 pi G r^2)
  (G = c_s = R = 1, so M = 2), collapses from its centre outwards behind an expansion wave that
  runs out at c_s. The mass inside r_in = 0.05 is a sink at the centre from the start; it accretes
  the infall at the constant rate 0.975 c_s^3 / G. The rate is measured from t = 3 r_in / c_s, once
  the gas at the inner edge has fallen in, to R / (2 c_s), when the rarefaction running in from the
  free surface meets the expansion wave. The viscosity acts where the compression grows (Cullen &
  Dehnen's switch): the infall converges everywhere but is no shock.
dim: 3
length: 2.0          # the sphere's diameter
resolution: 32       # lattice points across it before the radial stretch (17k particles)
domain:
  lo: [-4.0, -4.0, -4.0]
  hi: [4.0, 4.0, 4.0]
particles:
  - type: singular_isothermal_sphere
    radius: 1.0
    inner_radius: 0.05
    centre: [0.0, 0.0, 0.0]
  - type: sink       # the mass inside r_in, 2 c_s^2 r_in / G
    mass: 0.1
    position: [0.0, 0.0, 0.0]
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {eos: isothermal, sound_speed: 1.0, eta: 1.2, alpha: 1.0, switch: cullen_dehnen, h_max_factor: 100.0}
  self_gravity: {G: 1.0}
  sinks: {radius: 0.05, create: false}
time:
  end: 0.5
  cfl: 0.25
output:
  every: 0.1
  probes_every: 0.01
probes:
  sinks: {type: sinks}      # their number and mass: the accretion rate
  energy: {type: budget}
reference:
  type: shu
