description: >
  The flexible wing of wing_mesh_chain.yaml in incompressible laminar flow computed by the
  fluid node (PISO on the mesh node's moving eight-block grid, GCL honoured), at 2 degrees
  angle of attack: fluid -> interface (QUAD4 transfer) -> beam (modal Newmark) ->
  interface (rigid links) -> mesh node (master/slave + TFI) -> fluid. Five processes, the
  seed's coupled procedure in small. Coarse grid and short run: a demonstration and a
  test of the process graph, not a converged aerodynamic result.
time:
  dt: 0.0002
  steps: 100
coupling:
  scheme: serial-explicit
  order: [interface.displacements, mesh, fluid, interface.loads, structure]
  predictor: linear
run:
  progress: [fluid.cl, fluid.courant, structure.tip_deflection]
nodes:
  mesh:
    executable: mesh_node
    role: mesh
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: &grid
      generator: wing
      root_chord: 0.5
      tip_chord: 0.4
      semispan: 1.0
      quarter_chord_sweep: 0.8594
      chord_points: 17
      near_points: 9
      far_points: 6
      span_points: 13
      beyond_points: 5
    deformation: {beta: 0.015625, facmin: 50}
    quality: {min_volume_ratio: 0.05}
  fluid:
    executable: fluid_node
    role: fluid
    surface_mesh: wing
    volume_mesh: wing_grid
    grid: *grid
    flow:
      density: 1.2
      viscosity: 0.01          # a viscous fluid keeps the coarse laminar run well resolved
      algorithm: piso
      correctors: 4
    initial: {velocity: [9.994, 0.0, 0.349]}
    patches:
      far-field: {velocity: [9.994, 0.0, 0.349], pressure: 0.0}   # 10 m/s at 2 degrees
    reference: {velocity: 10.0, area: 0.45, length: 0.45, lift_direction: [-0.0349, 0, 0.9994],
                drag_direction: [0.9994, 0, 0.0349], moment_centre: [0.2, 0, 0], moment_axis: [0, 1, 0]}
    output: {vtk_every: 50}
  interface:
    executable: interface_node
    role: interface
    surface_mesh: wing
    structural_mesh: wing_beam
    method: beam
    elastic_axis: {root: [0.2, 0.0, 0.0], axis: [0.0, 1.0, 0.0]}
    quad_grid: {chordwise: 60, spanwise: 40}
    sides: {upper: upper, lower: lower}
  structure:
    executable: structure_node
    role: structure
    model: beam
    mesh_id: wing_beam
    modes: 4
    beam:
      length: 1.0
      elements: 10
      root: [0.2, 0.0, 0.0]
      EI: 40.0
      GJ: 15.0
      mass: 0.5
      inertia: 0.006
      offset: 0.0
