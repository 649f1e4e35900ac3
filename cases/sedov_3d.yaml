name: sedov_3d
description: >
  A point explosion (E = 1) in uniform gas (rho0 = 1, gamma 5/3) at the centre of a periodic unit
  box. The blast wave's radius follows R = 1.1517 (E t^2 / rho0)^(1/5); at t = 0.1, R = 0.459,
  short of the box's edge (run to t = 0.05 by default: R = 0.348). Ambient pressure 1e-6.
dim: 3
length: 1.0          # the box side
resolution: 32       # particles across the box
domain:
  lo: [-0.5, -0.5, -0.5]
  hi: [0.5, 0.5, 0.5]
  periodic: [true, true, true]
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
  end: 0.05           # R = 0.348
  cfl: 0.25           # energy drift 1.2e-3 at 0.3, within 1e-3 at 0.25
output:
  every: 0.005
reference:
  type: sedov
