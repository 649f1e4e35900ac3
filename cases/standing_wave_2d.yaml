name: standing_wave_2d
description: >
  Sloshing in a 1 m tank, water depth d = 0.5 m: the free surface starts at rest displaced as
  A cos(k x), k = pi / (1 m) (the first mode), A = 0.02 m (k A = 0.06: linear), with the
  hydrostatic pressure under the displaced surface. The period of the elevation at the left
  wall is compared with the linear dispersion relation omega^2 = g k tanh(k d): T = 1.182 s.
dim: 2
length: 0.5          # d, the water depth (m)
resolution: 25       # particles across the depth
domain:
  lo: [-0.2, -0.2]
  hi: [1.2, 1.0]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [1.0, 0.5]
    hydrostatic: true
    surface_wave: {amplitude: 0.02, wavenumber: 3.141592653589793}
  - type: walls
    lo: [0.0, 0.0]
    hi: [1.0, 0.8]
    sides: [x-, x+, y-]
physics:
  kernel: quintic_spline   # small waves and still water, as the viscous cases: Wendland C2 at 1.3 dx has a
  h_factor: 1.0            # lattice error that makes gravity waves run fast (README, "Choosing the kernel")
  density: continuity
  eos: {type: tait, rho0: 1000.0, c0: 22.15, gamma: 7.0}   # 10 sqrt(g d)
  viscosity: {alpha: 0.02}
  gravity: [0.0, -9.81]
  walls: {slip: free_slip}
  delta_sph: {delta: 0.1}
time:
  end: 3.6             # three periods
  cfl: 0.25
output:
  every: 0.02
reference:
  type: standing_wave
