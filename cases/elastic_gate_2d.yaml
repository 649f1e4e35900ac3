name: elastic_gate_2d
description: >
  Antoci, Gallati & Sibilla (2007): a water column 0.1 m wide and 0.14 m high held by a rubber
  gate 0.079 m long and 0.005 m thick, clamped at its top to a rigid wall that holds the water
  above it, its lower end free on the floor. At t = 0 the water pushes the gate open and flows
  out beneath it. The gate is a finite-element structure (St Venant-Kirchhoff, Q9 elements,
  Newmark's implicit steps) coupled to the liquid through interface markers; its free end's displacement is compared
  with the experiment's over 0..0.36 s.
dim: 2
length: 0.1          # the column's width (m)
resolution: 100      # particles across it: dx = 1 mm, five markers through the gate
domain:
  lo: [-0.02, -0.02]
  hi: [1.26, 0.2]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [0.1, 0.14]
    hydrostatic: true
  - type: walls              # the tank: its left wall and a floor long enough for the outflow
    lo: [0.0, 0.0]
    hi: [1.25, 0.2]
    sides: [x-, y-]
  - type: walls              # the rigid wall above the gate, from its clamp up
    lo: [0.0, 0.079]
    hi: [0.1, 0.2]
    sides: [x+]
  - type: structure          # the rubber gate, clamped along its top edge
    rectangle: {lo: [0.1, 0.0], hi: [0.105, 0.079], nx: 16, ny: 2}
    rho0: 1100.0
    youngs_modulus: 1.2e+7   # Antoci's value (others use 10 MPa; see the README's validation table)
    poisson_ratio: 0.4
    model: st_venant_kirchhoff
    clamp: [top]
    # implicit, one step a fluid step: explicit sub-steps (40 a fluid step) under the held load let
    # the interface's fast modes grow at 1 mm until the gate fails at t = 0.167 s
    integrator: newmark
physics:
  kernel: wendland_c2
  h_factor: 1.3
  density: continuity
  # c0 = 10 x the outflow's speed sqrt(2 g H) = 1.66 m/s
  eos: {type: tait, rho0: 1000.0, c0: 20.0, gamma: 7.0, tension: false}
  viscosity: {alpha: 0.02}
  gravity: [0.0, -9.81]
  walls: {slip: free_slip}
  delta_sph: {delta: 0.1}
time:
  end: 0.36
  cfl: 0.25
output:
  every: 0.02
  probes_every: 0.002
probes:
  tip: {type: displacement, at: [0.1025, 0.0]}   # the gate's free end, mid-thickness
reference:
  type: elastic_gate
