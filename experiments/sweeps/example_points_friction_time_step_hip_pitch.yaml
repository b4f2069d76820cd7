# One setting at a time around the base, with the base itself as the control inside the sweep (the
# same seeds at every point): a screening budget, as example_max_torque.yaml.
#   bipedga sweep experiments/sweeps/example_points_friction_time_step_hip_pitch.yaml --out runs/sweeps/example_points
# What it depends on (issue 28): today's defaults, on purpose (the README's example: nothing stored was made by it,
# so it pins nothing, and sweep says so when it runs). A sweep whose results are kept pins its settings:
# see results/screens/*/sweep.yaml.
base: ../decoupled.yaml
points:
  - {}                                   # the base (DIR/base/)
  - {physics.friction: 5.0}              # near the lab's later no-slip contact
  - {physics.time_step: 0.01}            # the paper's other time step
  - {body.hip_pitch_range: [-0.349066, 0.349066]}   # +-pi/9
overrides:
  ga: {population: 60, generations: 30}
  run: {seed: 1, replicates: 3}
rerun_steps: 5000
