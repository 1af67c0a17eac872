# aoa1.yaml driven to its static aeroelastic equilibrium in large steps: the same flow,
# beam, mapping and grid motion, but SIMPLE (15 outer iterations a step, backward Euler) at
# dt = 0.02 s, 100 times aoa1.yaml's, so that the slow tail of the starting transient
# (still 0.35 % of the tip deflection at aoa1.yaml's t = 0.6 s) is passed in 100 steps. With the time-step-independent interpolation the
# settled state depends neither on dt nor on the under-relaxation (docs/fluid.md), so it is
# the one aoa1.yaml tends to. Newmark with delta = 0.6 (alpha = (delta + 1/2)^2 / 4) damps
# the beam's high modes, which dt = 0.02 does not resolve. The grid study runs it on each
# level: scripts/agard_validate --grids xcoarse,coarse,medium (docs/agard.md "Grid
# convergence"; on the fine grid it diverges).
base: aoa1.yaml
time:
  dt: 0.02
  steps: 100                   # 2 s; the tip deflection is within 1e-4 of its end value by 1.5 s
run:
  progress: [fluid.cl, fluid.pressure_residual, structure.tip_deflection, structure.static_residual_mean]
nodes:
  fluid:
    flow:
      algorithm: simple
      outer_iterations: 15
      outer_tolerance: 1.0e-5  # not reached in 15 iterations: each step stops at 15
    courant_limit: 0           # the Courant number is in the hundreds: no PISO here
    output: {vtk_every: 25}
  structure:
    newmark: {alpha: 0.3025, delta: 0.6}
    output: {span_every: 1, residual_window: 10}   # static_residual_mean over the last 0.2 s
