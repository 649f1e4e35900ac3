name: noh_2d
description: >
  Noh's implosion (gamma 5/3): cold gas (rho0 = 1, p ~ 0) streams towards the centre at unit
  speed everywhere. A shock moves out at (gamma - 1) t / 2 = t / 3, behind it rho = 16 rho0 in
  2D; at t = 0.3 the shock is at r = 0.1. The box's edge is an inflow with nothing beyond it:
  material from distance r0 meets the shock at t = 3 r0 / 4, so the unit box is good until
  t = 0.375. SPH heats the centre ("wall heating"), so the plateau is measured between 0.25 and
  0.75 of the shock radius.
dim: 2
length: 1.0          # the box side
resolution: 100      # particles across the box
domain:
  lo: [-0.5, -0.5]
  hi: [0.5, 0.5]
particles:
  - type: noh
    rho0: 1.0
    speed: 1.0
    p_ambient: 1.0e-6
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {gamma: 1.6666666666666667, eta: 1.2, alpha: 1.0, switch: balsara, conductivity: 1.0}
time:
  end: 0.3
  cfl: 0.3
output:
  every: 0.03
reference:
  type: noh
