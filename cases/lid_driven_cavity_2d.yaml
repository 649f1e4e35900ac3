name: lid_driven_cavity_2d
description: >
  Lid-driven cavity at Re = U L / nu = 100: a unit square of liquid at rest, closed by no-slip
  walls, whose lid (the top wall) starts sliding at U = 1 m/s along itself. Run to t U / L = 20,
  the steady vortex; its centreline velocities are compared with Ghia, Ghia & Shin (1982). The
  transport-velocity formulation as Adami, Hu & Adams (2013) ran this case: density by
  summation of the particles' own number density, background pressure rho0 c0^2, the quintic
  spline at h = dx. (The Taylor-Green case's variant, an integrated density with density
  diffusion and the neighbour-average pressure subtracted, lets a particle through the wall in
  the lid's downstream corner at t = 4.)
dim: 2
length: 1.0          # L, the side of the cavity (m)
resolution: 50       # particles across it
domain:
  lo: [-0.2, -0.2]
  hi: [1.2, 1.2]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [1.0, 1.0]
  - type: walls
    lo: [0.0, 0.0]
    hi: [1.0, 1.0]
    velocity: [1.0, 0.0]    # the lid slides along itself: its particles stay put
    moving_sides: [y+]
physics:
  kernel: quintic_spline
  h_factor: 1.0
  density: summation
  eos: {type: linear, rho0: 1.0, c0: 10.0}    # c0 = 10 U
  viscosity: {nu: 0.01}                        # Re = 100
  walls: {slip: no_slip}
  transport_velocity: {background_pressure: 100.0}   # p_b = rho0 c0^2
time:
  end: 20.0
  cfl: 0.25
output:
  every: 0.1
  start: 18.0
reference:
  type: cavity
  average_over: 2.0    # t U / L from 18 to 20: the steady state, through the acoustic noise
