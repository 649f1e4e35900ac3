name: boss_bodenheimer_3d
description: >
  Boss & Bodenheimer's (1979) rotating cloud, in the form of Bate & Burkert (1997): a uniform
  sphere (G = M = R = 1; physically 1 solar mass within 5e16 cm, 3.82e-18 g/cm^3) in solid rotation
  about z with an m = 2 density perturbation of 10 %, thermal and rotational energies 0.26 and 0.16
  of the gravitational (c_s = 0.3225, Omega = 0.6928), the free-fall time 1.11. Bate & Burkert
  find it collapses to a bar that fragments into a binary once the Jeans mass is resolved (about
  3e4 particles and more: resolution 40 and up). The gas is isothermal until rho_crit = 625
  (1e-14 g/cm^3) and stiffens above it (gamma 5/3); sinks of radius 0.01 (33 AU) form above 6250. The showcase:
  `sph-mpi plot OUTPUT --column --extent 0.15` draws the column density and the sinks.
dim: 3
length: 2.0          # the cloud's diameter
resolution: 32       # lattice points across it (17k particles)
domain:
  lo: [-4.0, -4.0, -4.0]
  hi: [4.0, 4.0, 4.0]
particles:
  - type: rotating_cloud
    mass: 1.0
    radius: 1.0
    omega: 0.6928
    perturbation: 0.1
    mode: 2
    centre: [0.0, 0.0, 0.0]
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {eos: barotropic, sound_speed: 0.3225, rho_crit: 625.0, gamma: 1.6666666666666667, eta: 1.2,
        alpha: 1.0, switch: cullen_dehnen, h_max_factor: 100.0}
  self_gravity: {G: 1.0}
  sinks: {radius: 0.01, rho_crit: 6250.0}
time:
  end: 1.6
  cfl: 0.25
output:
  every: 0.05
  probes_every: 0.005
probes:
  sinks: {type: sinks}
  energy: {type: budget}
