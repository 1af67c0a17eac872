# aoa1.yaml with implicit coupling: every step iterated (IQN-ILS) until the beam's
# displacements change by less than 1e-6 relative. Same time step; the settled state is the
# explicit scheme's at half the step (docs/agard.md, scripts/agard_validate).
base: aoa1.yaml
coupling:
  scheme: implicit
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 2}
  convergence:
    fields: [StructuralDisplacement/agard_beam]
    relative: 1.0e-6
    max_iterations: 20
