name: jeans_3d
description: >
  Jeans's (1902) instability: an isothermal gas (rho0 = c_s = 1) at rest in a periodic box
  1 x 1/4 x 1/4 with a density wave rho = rho0 (1 - A cos 2 pi x) of amplitude 1e-3. With
  G = 2 pi, 4 pi G rho0 is twice c_s^2 k^2: the wave is longer than the Jeans length and grows
  as cosh(gamma t), gamma^2 = 4 pi G rho0 - c_s^2 k^2 (gamma = 2 pi), about 3 e-folds by t = 0.5.
  Gravity by a particle mesh in the periodic box (Poisson's equation with the mean density
  taken out). `--set physics.self_gravity.G=0.785398` makes it a stable wave, an oscillation of
  omega = sqrt(c_s^2 k^2 - 4 pi G rho0) = 2 pi / sqrt(2).
dim: 3
length: 1.0          # the box along x: one wavelength
resolution: 32       # particles along it (32 x 8 x 8)
domain:
  lo: [0.0, 0.0, 0.0]
  hi: [1.0, 0.25, 0.25]
  periodic: [true, true, true]
particles:
  - type: jeans_wave
    rho0: 1.0
    amplitude: 1.0e-3
    wavelength: 1.0
physics:
  scheme: gas
  kernel: cubic_spline
  gas: {eos: isothermal, sound_speed: 1.0, eta: 1.2, alpha: 1.0, switch: cullen_dehnen}
  self_gravity: {G: 6.283185307179586, solver: mesh}
time:
  end: 0.5
  cfl: 0.25
output:
  every: 0.025
reference:
  type: jeans
