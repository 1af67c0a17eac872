description: >
  The wing of wing_surface_piston.yaml with its CFD volume grid: the mesh node owns an
  eight-block O-H grid around the wing (NACA 65A004 section) and announces its wall
  patches as the wetted surface; piston theory on those patches -> interface node (the
  seed's QUAD4 transfer) -> beam -> interface node (rigid links) -> surface displacements
  -> mesh node (master/slave decay + transfinite interpolation) -> VolumeMesh per block.
time:
  dt: 0.0005
  steps: 400
coupling:
  scheme: implicit
  order: [interface.displacements, mesh, fluid, interface.loads, structure]
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 4}
  convergence:
    fields: [StructuralDisplacement/wing_beam, StructuralLoads/wing_beam]
    relative: 1.0e-10
    max_iterations: 30
run:
  progress: [structure.tip_deflection, mesh.min_volume_ratio]
nodes:
  mesh:
    executable: mesh_node
    role: mesh
    surface_mesh: wing
    volume_mesh: wing_grid
    grid:
      generator: wing
      root_chord: 0.5
      tip_chord: 0.4
      semispan: 1.0
      quarter_chord_sweep: 0.8594   # elastic axis (40 % chord) straight along y at x = 0.2
      chord_points: 17
      near_points: 9
      far_points: 6
      span_points: 13
      beyond_points: 5
    deformation: {beta: 0.015625, facmin: 50, blending: hermite, rigid_motion: none}
    quality: {min_volume_ratio: 0.05}
    output: {vtk_every: 50}
  fluid:
    executable: aero_node
    role: fluid
    model: piston-surface
    geometry: announced
    mesh_id: wing
    mach: 2.0
    density: 0.4
    dynamic_pressure: 60000.0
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
      EI: 4000.0
      GJ: 1500.0
      mass: 5.0
      inertia: 0.06
      offset: 0.05
    initial:
      modal_velocity: [1.0, 1.0, 0.5, 0.5]
