name: poiseuille_2d
description: >
  Body-force driven flow between fixed plates y = 0 and y = L, periodic in x (Morris, Fox & Zhu
  1997): L = 1 mm, nu = 1e-6 m^2/s, F = 1e-4 m/s^2, so u_max = F L^2 / (8 nu) = 1.25e-5 m/s and
  Re = u_max L / nu = 0.0125: creeping flow, the viscous time step governs. Starts at rest;
  compared with the series solution while it develops and at steady state.
dim: 2
length: 1.0e-3       # L, the channel width (m)
resolution: 20       # particles across the channel
domain:
  lo: [0.0, 0.0]
  hi: [0.5e-3, 1.0e-3]
  periodic: [true, false]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [0.5e-3, 1.0e-3]
  - type: walls
    lo: [0.0, 0.0]
    hi: [0.5e-3, 1.0e-3]
    sides: [y-, y+]
physics:
  kernel: quintic_spline   # the Laplacian's lattice moment error of Wendland C2 at 1.3 dx is 2.6 %
  h_factor: 1.0
  density: continuity
  eos: {type: linear, rho0: 1000.0, c0: 1.25e-4}   # 10 u_max
  viscosity: {nu: 1.0e-6}
  gravity: [1.0e-4, 0.0]                           # the driving body force F
  walls: {slip: no_slip}
time:
  end: 1.0             # 1 L^2/nu: the slowest mode has decayed by e^-pi^2
  cfl: 0.25
output:
  every: 0.05
reference:
  type: poiseuille
