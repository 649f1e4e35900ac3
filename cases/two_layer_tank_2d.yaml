name: two_layer_tank_2d
description: >
  Two liquids at rest in a 2 m wide tank: a light one (rho0 500 kg/m^3, 0.5 m deep) resting on
  water (rho0 1000 kg/m^3, 0.5 m deep), each started from its own EOS-consistent hydrostatic
  density under the weight of the layer above. Exact solution: p = 500 g (1 - y) above the
  interface at y = 0.5 m, p = 500 g 0.5 + 1000 g (0.5 - y) below it; run to t sqrt(g/H) = 20.
dim: 2
length: 1.0          # H, the total depth (m)
resolution: 20       # particles across the depth
domain:
  lo: [-0.3, -0.3]
  hi: [2.3, 1.5]
materials:
  light: {rho0: 500.0}        # c0 physics.eos's: the same 10 sqrt(g H)
particles:
  - type: fluid_block         # water, physics.eos's liquid (material 0)
    lo: [0.0, 0.0]
    hi: [2.0, 0.5]
    hydrostatic: true
  - type: fluid_block
    material: light
    lo: [0.0, 0.5]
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
reference:
  average_over: 0.64   # each particle's pressure averaged over the ringing
  type: hydrostatic_layers
