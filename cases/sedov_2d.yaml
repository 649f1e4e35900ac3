name: sedov_2d
description: >
  A point explosion (E = 1) in uniform gas (rho0 = 1, gamma 5/3) at the centre of a periodic unit
  box. The blast wave's radius follows R = 1.1538 (E t^2 / rho0)^(1/4); at t = 0.1, R = 0.365,
  short of the box's edge. The ambient pressure is 1e-6, so the energy contrast is ~1e7.
dim: 2
length: 1.0          # the box side
resolution: 100      # particles across the box
domain:
  lo: [-0.5, -0.5]
  hi: [0.5, 0.5]
  periodic: [true, true]
particles:
  - type: sedov
    rho0: 1.0
    energy: 1.0
    p_ambient: 1.0e-6
    radius: 2.0        # deposited within 2 particle spacings, kernel-weighted
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {gamma: 1.6666666666666667, eta: 1.2, alpha: 1.0, switch: balsara, conductivity: 1.0}
time:
  end: 0.1
  cfl: 0.3
output:
  every: 0.01
reference:
  type: sedov
