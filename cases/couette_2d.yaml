name: couette_2d
description: >
  Start-up of plane Couette flow: fluid at rest between plates y = 0 and y = L = 1 mm, periodic
  in x; at t = 0 the top plate starts sliding at V0 = 1.25e-5 m/s (nu = 1e-6 m^2/s, Re = V0 L /
  nu = 0.0125). Compared with the series solution u = V0 y / L + sum 2 V0 / (n pi) (-1)^n
  sin(n pi y / L) exp(-nu n^2 pi^2 t / L^2) (Morris et al. 1997).
dim: 2
length: 1.0e-3       # L, the gap (m)
resolution: 20       # particles across the gap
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
    velocity: [1.25e-5, 0.0]
    moving_sides: [y+]
physics:
  kernel: quintic_spline   # as Poiseuille: the Laplacian of Wendland C2 at 1.3 dx has a 2.6 % lattice error
  h_factor: 1.0
  density: continuity
  eos: {type: linear, rho0: 1000.0, c0: 1.25e-4}   # 10 V0
  viscosity: {nu: 1.0e-6}
  walls: {slip: no_slip}
time:
  end: 0.5             # 0.5 L^2/nu: the slowest mode has decayed by e^-5
  cfl: 0.25
output:
  every: 0.05
reference:
  type: couette
