name: taylor_green_2d
description: >
  The decaying 2D Taylor-Green vortex in the periodic unit box, U = 1 m/s, Re = U L / nu = 100.
  Exact: u = -U e^{bt} cos(2 pi x) sin(2 pi y), v = U e^{bt} sin(2 pi x) cos(2 pi y),
  b = -8 pi^2 / Re; at t = 2, max|u| / U = e^{-1.579} = 0.206.
dim: 2
length: 1.0          # the box side L (m)
resolution: 50       # particles across the box
domain:
  lo: [0.0, 0.0]
  hi: [1.0, 1.0]
  periodic: [true, true]
particles:
  - type: taylor_green
    velocity: 1.0
    # A perfect lattice is metastable: at t ~ 0.15 it reorganises abruptly under the background
    # pressure (L1 error 8.6 % at t = 0.5, resolution 50); a 0.1 dx random start avoids it (0.76 %).
    perturbation: 0.1
# The scheme: the transport-velocity formulation (Adami 2013) keeps the particles evenly
# spaced; the pressure follows an integrated density (continuity + density diffusion) so it
# starts from the exact field, and the pressure force subtracts each particle's neighbour
# average (Basa et al. 2009) -- together the EDAC recipe of Ramachandran & Puri (2019) within
# WCSPH. Plain WCSPH loses the vortex (decay error -71 % by t = 0.5); without the average
# subtraction the L1 error is 49 % at t = 0.5. The quintic spline at h = dx: Wendland C2 at
# 1.3 dx has a 5 % lattice error in the pressure gradient.
physics:
  kernel: quintic_spline
  h_factor: 1.0
  density: continuity
  eos: {type: linear, rho0: 1.0, c0: 10.0}    # c0 = 10 U
  viscosity: {nu: 0.01}                        # Re = 100
  delta_sph: {delta: 1.0}
  transport_velocity: {background_pressure: 100.0, subtract_average_pressure: true}   # p_b = rho0 c0^2
time:
  end: 2.0
  cfl: 0.25
output:
  every: 0.1
reference:
  type: taylor_green
