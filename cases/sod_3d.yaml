name: sod_3d
description: >
  Sod's shock tube in 3D: a periodic column 2 long and 0.2 x 0.2 across, the dense state on a
  lattice of spacing dx and the light one at 2 dx (equal masses, rho ratio 8). The interface
  lies across the column, so a decomposition along x splits the shock between ranks. Compared
  with the exact solution along x over [0, 1] at t = 0.2.
dim: 3
length: 1.0
resolution: 60       # particles per unit length in the dense state
domain:
  lo: [-0.5, 0.0, 0.0]
  hi: [1.5, 0.2, 0.2]
  periodic: [true, true, true]
particles:
  - type: shock_tube
    lo: [-0.5, 0.0, 0.0]
    hi: [1.5, 0.2, 0.2]
    x0: 0.5
    left: {rho: 1.0, p: 1.0}
    right: {rho: 0.125, p: 0.1}
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {gamma: 1.4, eta: 1.2, alpha: 1.0, switch: balsara, conductivity: 1.0}
time:
  end: 0.2
  cfl: 0.3
output:
  every: 0.05
reference:
  type: riemann
  window: [0.0, 1.0]
