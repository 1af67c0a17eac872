description: >
  A mass-spring oscillator hung at the tip of a cantilever bending-torsion beam, coupled
  implicitly. The structure alternatives (modal Newmark, SUNDIALS direct, a modal file,
  a typical section) are swapped by editing nodes.structure only.
time:
  dt: 0.002
  steps: 300
coupling:
  scheme: implicit
  order: [fluid, structure]
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 4}
  convergence:
    fields: [StructuralDisplacement/beam, StructuralLoads/beam]
    absolute: 1.0e-11
    max_iterations: 30
run:
  progress: [structure.tip_deflection, fluid.x]
nodes:
  fluid:
    executable: oscillator_node
    role: fluid
    side: fluid
    mesh_id: beam
    points: 11
    attach_point: 10
    mass: 0.2
    stiffness: 0.0
    coupling_stiffness: 400.0
    initial_displacement: 0.01
  structure:
    executable: structure_node
    role: structure
    model: beam
    solver: modal
    mesh_id: beam
    modes: 30
    beam:
      length: 0.762
      elements: 10
      axis: [0.0, 1.0, 0.0]
      EI: 250.0
      GJ: 120.0
      mass: 1.9
      inertia: 0.01
      offset: 0.02
