name: dam_break_3d
description: >
  The Martin & Moyce column (width a = 1 m, height 2a) in 3D: a slab 0.5 a deep between side
  walls, in a 4a x 3a tank; y is up as in 2D, z spans the depth. The default resolution is a
  CI-sized demonstration (5 particles through the depth): the thin surge tongue is not resolved
  after T ~ 2; compare the front with the experiment from resolution 20 up.
dim: 3
length: 1.0          # a, the column width (m)
resolution: 10       # particles across the column width
domain:
  lo: [-0.3, -0.3, -0.3]
  hi: [4.3, 3.3, 0.8]
particles:
  - type: fluid_block
    lo: [0.0, 0.0, 0.0]
    hi: [1.0, 2.0, 0.5]
    hydrostatic: true
  - type: walls
    lo: [0.0, 0.0, 0.0]
    hi: [4.0, 3.0, 0.5]
    sides: [x-, x+, y-, z-, z+]
physics:
  kernel: wendland_c2
  h_factor: 1.3
  density: continuity
  eos: {type: tait, rho0: 1000.0, c0: 62.64, gamma: 7.0}   # c0 = 10 sqrt(2 g 2a)
  # Free-slip walls: with no-slip ones the artificial viscosity brakes a slab only a few particles
  # deep far more than in 2D (front 24 % behind the experiment at T = 2.5, resolution 10).
  viscosity: {alpha: 0.1}
  gravity: [0.0, -9.81, 0.0]
  walls: {slip: free_slip}
  delta_sph: {delta: 0.1}
time:
  end: 0.6773          # T = t sqrt(2 g / a) = 3
  cfl: 0.25
output:
  every: 0.03387       # 20 snapshots
reference:
  type: martin_moyce
