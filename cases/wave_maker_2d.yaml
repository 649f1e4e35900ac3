name: wave_maker_2d
description: >
  A piston wavemaker at one end of a flume 6 m long, water 0.5 m deep: the piston oscillates
  with amplitude 0.02 m (stroke S = 0.04 m) and period 1.2 s (kd = 1.53), ramped up over two
  periods. The wave height at a gauge 1.5 m from the piston, over the last 4.6 s of the run
  (before the reflection from the far wall returns to it, at about 9.6 s), is compared with
  linear wavemaker theory: H / S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) = 1.42 (Biesel).
dim: 2
length: 0.5          # d, the water depth (m)
resolution: 20       # particles across the depth
domain:
  lo: [-0.3, -0.3]
  hi: [6.3, 1.0]
particles:
  - type: fluid_block
    lo: [0.0, 0.0]
    hi: [6.0, 0.5]
    hydrostatic: true
  - type: walls              # floor and far wall, at rest (reaching under the piston's travel)
    lo: [-0.15, 0.0]
    hi: [6.0, 0.75]
    sides: [y-, x+]
  - type: walls              # the piston: dummy layers behind the face x = 0, moving as one body
    lo: [0.0, 0.0]
    hi: [6.0, 0.75]
    sides: [x-]
    motion: {type: sinusoidal, amplitude: [0.02, 0.0], period: 1.2, ramp: 2.4}
physics:
  kernel: quintic_spline   # small waves and still water, as the viscous cases: Wendland C2 at 1.3 dx has a
  h_factor: 1.0            # lattice error that makes gravity waves run fast (README, "Choosing the kernel")
  density: continuity
  eos: {type: tait, rho0: 1000.0, c0: 22.15, gamma: 7.0}   # c0 = 10 sqrt(g d)
  viscosity: {alpha: 0.02}
  gravity: [0.0, -9.81]
  walls: {slip: free_slip}
  delta_sph: {delta: 0.1}
time:
  end: 9.0
  cfl: 0.25
output:
  every: 0.02
  start: 4.4
reference:
  type: wavemaker
  gauge: 1.5
  average_over: 4.6    # t = 4.4 .. 9: the waves steady at the gauge, no reflection yet
