name: sod_1d
description: >
  Sod's shock tube (gamma 1.4): left (rho, p, u) = (1, 1, 0), right (0.125, 0.1, 0), meeting at
  x0 = 0.5; compared with the exact Riemann solution at t = 0.2. The tube [0, 1] is the middle of
  a periodic domain [-0.5, 1.5]: its second interface, at the ends, sends waves that do not
  reach [0, 1] by t = 0.2, so no boundary particles are needed.
dim: 1
length: 1.0          # the tube
resolution: 1280     # particles per unit length in the dense state: 640 + 80 particles in the tube
domain:
  lo: [-0.5]
  hi: [1.5]
  periodic: [true]
particles:
  - type: shock_tube
    lo: [-0.5]
    hi: [1.5]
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
  every: 0.02
reference:
  type: riemann
  window: [0.0, 1.0]
