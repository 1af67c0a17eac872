# aoa1.yaml with implicit coupling: every step iterated (IQN-ILS) until the beam's
# displacements change by less than 1e-5 relative. Same time step; the settled state is the
# explicit scheme's at half the step (docs/agard.md, scripts/agard_validate). 1e-6 is at the
# noise floor of the iteration (the flow's linear-solver tolerances): there the residual
# stalls between 1e-6 and 3e-5 in some steps, and after 20 unconverged iterations the next
# step diverged.
base: aoa1.yaml
coupling:
  scheme: implicit
  predictor: linear
  acceleration: {method: iqn-ils, omega: 0.5, reuse: 2}
  convergence:
    fields: [StructuralDisplacement/agard_beam]
    relative: 1.0e-5
    max_iterations: 20
