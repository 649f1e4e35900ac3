name: dam_break_2d
description: >
  Collapse of a water column of width a = 1 m and height 2a in a 4a x 4a tank (Martin & Moyce
  1952, n^2 = 2; the geometry of PySPH's dam_break_2d). The surge front is compared with the
  experiment in T = t sqrt(2 g / a) until it reaches the far wall (T ~ 3.3).
dim: 2
length: 1.0          # a, the column width (m)
resolution: 25       # particles across the column width
domain:
  lo: [-0.3, -0.3]
  hi: [4.3, 4.3]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [1.0, 2.0]
    hydrostatic: true
  - type: walls
    lo: [0.0, 0.0]
    hi: [4.0, 4.0]
    sides: [x-, x+, y-]
physics:
  kernel: wendland_c2
  h_factor: 1.3
  density: continuity
  eos: {type: tait, rho0: 1000.0, c0: 62.64, gamma: 7.0}   # c0 = 10 sqrt(2 g 2a)
  # Artificial viscosity acting between fluid and walls too, as PySPH's WCSPH does; alpha 0.25 is
  # the value of PySPH's dam_break_3d (its dam_break_2d takes 0.1). That wall friction is numerical
  # (it scales with h) and holds the front back: for T in 1..2.6 the front leads Martin & Moyce by
  # 5.6 % at most here, by 11 % with alpha 0.1 at resolution 34 (PySPH's own run: 13 %,
  # benchmarks/results/vs_pysph.md), by 12-16 % with free-slip walls; the lead grows with
  # resolution (their gate opened in finite time).
  viscosity: {alpha: 0.25}
  gravity: [0.0, -9.81]
  walls: {slip: no_slip}
  delta_sph: {delta: 0.1}
time:
  end: 0.6773          # T = t sqrt(2 g / a) = 3
  cfl: 0.25
output:
  every: 0.02258       # T every 0.1: 30 snapshots
  probes_every: 0.002258   # T every 0.01
reference:
  type: martin_moyce
probes:              # probes.csv
  front: {type: front}                                              # the surge front's x (m)
  wall_sensor: {type: point, field: pressure, at: [4.0, 0.16]}      # on the far wall's face, 0.16 a up
  far_wall: {type: force, from: [4.0, 0.0], to: [4.0, 4.0]}         # the liquid's push on the far wall
  level_mid: {type: gauge, x: 2.0}                                  # the surface height at x = 2 a
