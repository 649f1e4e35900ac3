name: taylor_green_2d
description: >
  The decaying 2D Taylor-Green vortex in the periodic unit box, U = 1 m/s, Re = U L / nu = 100.
  Exact: u = -U e^{bt} cos(2 pi x) sin(2 pi y), v = U e^{bt} sin(2 pi x) cos(2 pi y),
  b = -8 pi^2 / Re; at t = 2, max|u| / U = e^{-1.579} = 0.206.
dim: 2
length: 1.0          # the box side L (m)
resolution: 50       # particles across the box
domain:
  lo: [0.0, 0.0]
  hi: [1.0, 1.0]
  periodic: [true, true]
particles:
  - type: taylor_green
    velocity: 1.0
physics:
  kernel: wendland_c2
  h_factor: 1.3
  density: summation
  eos: {type: linear, rho0: 1.0, c0: 10.0}    # c0 = 10 U
  viscosity: {nu: 0.01}                        # Re = 100
time:
  end: 2.0
  cfl: 0.25
output:
  every: 0.1
reference:
  type: taylor_green
