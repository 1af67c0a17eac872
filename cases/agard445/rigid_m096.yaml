description: >
  The rigid AGARD 445.6 wing at Mach 0.96 and 1 degree in Euler flow (issue: compressible
  flow), the fluid node alone with the compressible model on the mesh node's coarse O-H
  grid (34 320 cells): Yates' flutter test point's density 0.0634 kg/m^3 and speed of
  sound 324.0 m/s (../shared/reference/agard445.md), U = 311.0 m/s. Marched in time at
  an acoustic Courant number of about 330 in the smallest cells until C_L settles (0.0758
  with the trailing-edge blend, 0.0917 without; xcoarse 0.0763, 8.7 % above rhoCentralFoam
  on that grid, the sign and size of Partita's error on coarse 2-D grids: docs/benchmarks.md).
  Other grids: --set nodes.fluid.grid.level=xcoarse. The far field lies 10 root chords
  away (the grids' default); at 40, C_L is 6.5 % higher and within 0.4 % of 80's
  (docs/fluid.md, "The far field's distance"): --set nodes.fluid.grid.far_field=40, and
  more steps for the larger domain to settle.
time:
  dt: 0.000166                 # acoustic Courant number about 330 in the smallest cell of the coarse grid
  steps: 500
coupling:
  scheme: serial-explicit
  order: [fluid]
run:
  progress: [fluid.cl, fluid.cd, fluid.max_mach, fluid.outer_iterations]
nodes:
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: wing
    grid:
      generator: wing
      level: coarse
      trailing_edge_blend: 0.04   # the trailing-edge fan over a few columns: the coarse grid's steps converge (docs/benchmarks.md)
    flow:
      model: compressible
      inviscid: true
      outer_iterations: 5
    free_stream: {mach: 0.96, density: 0.0634, sound_speed: 324.0, angle_of_attack: 1.0}
    reference: {area: 0.3532, length: 0.5587, moment_centre: [0.27935, 0, 0], moment_axis: [0, 1, 0]}
    output: {vtk_every: 100}
