name: hydrostatic_tank_2d
description: >
  Water at rest in a 2 m wide tank, depth H = 1 m, started from the EOS-consistent hydrostatic
  density. Exact solution p = rho0 g (H - y); run to t sqrt(g/H) = 20.
dim: 2
length: 1.0          # H, the water depth (m)
resolution: 20       # particles across the depth
domain:
  lo: [-0.3, -0.3]
  hi: [2.3, 1.5]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [2.0, 1.0]
    hydrostatic: true
  - type: walls
    lo: [0.0, 0.0]
    hi: [2.0, 1.2]
    sides: [x-, x+, y-]
physics:
  kernel: quintic_spline   # small waves and still water, as the viscous cases: Wendland C2 at 1.3 dx has a
  h_factor: 1.0            # lattice error that makes gravity waves run fast (README, "Choosing the kernel")
  density: continuity
  eos: {type: tait, rho0: 1000.0, c0: 31.32, gamma: 7.0}   # c0 = 10 sqrt(g H)
  viscosity: {alpha: 0.1}
  gravity: [0.0, -9.81]
  walls: {slip: free_slip}
  delta_sph: {delta: 0.1}
time:
  end: 6.386           # t sqrt(g/H) = 20
  cfl: 0.25
output:
  every: 0.01          # over the last 0.64 s (4.6 periods of the acoustic ringing, 4 H / c0 = 0.14 s)
  start: 5.746
  probes_every: 0.01
probes:             # written to probes.csv every output.probes_every
  bottom: {type: point, field: pressure, at: [1.0, 0.05]}      # dx above the floor: rho0 g (H - 0.05) = 9320 Pa
  right_wall: {type: force, from: [2.0, 0.0], to: [2.0, 1.2]}  # rho0 g H^2 / 2 = 4905 N/m along +x
  level: {type: gauge, x: 1.0}
reference:
  average_over: 0.64   # each particle's pressure averaged over the ringing
  type: hydrostatic
