# results/screens/screen40: the sweep file as run (experiments/sweeps/screen40.yaml at commit 547b734650, now
# experiments/sweeps/screen40_weight_scale_x2_by_controller.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen40/sweep.yaml --out runs/sweeps/screen40
#
# The sweep file's own comment, as run:
# Screen 40 (issue 13, results/README.md section 36): gene -> weight between the new default (x 1)
# and the old (x 3). Screen 37 ran x 1 (now the default: results/decoupled and
# results/global_sensing) but never its x 2 point. Is x 1 a peak, or the edge of a plateau that
# x 2 shares? Both conditions at x 2 under today's defaults (torque 75, positions x 0.001).
# Controls: results/decoupled and results/global_sensing at generation 60
# (champions_by_generation_5000.csv: 3 of 6 and 5 of 6 walk 5000 steps).
# Seed 2003, population 200, 6 replicates, 60 generations; champions re-run for 5000 steps.
pinned: true
specs: specs
spec:
  name: decoupled
  controller: decoupled
  body:
    segment_length: 1.6
    socket_radius: 0.2
    socket_mass: 1.0
    knee_height: 1.8
    hip_separation: 1.6
    foot_radius: 0.4
    foot_length: 0.8
    foot_mass: 1.0
    radius_range: [0.04, 0.16]
    mass_range: [0.1, 0.4]
    hip_pitch_range: [-0.4487989505128276, 0.4487989505128276]
    hip_roll_range: [-0.2617993877991494, 0.2617993877991494]
    knee_range: [-1.5707963267948966, 0.0]
    self_collision: true
  actuator:
    kp: 3.0
    output_map: range
    max_torque: 75.0
  physics:
    time_step: 0.008
    gravity: 9.8
    friction: 1.0
    restitution: 0.0
    spinning_friction: 0.2
    linear_damping: 0.04
    angular_damping: 0.04
    solver_iterations: 50
    solver_residual_threshold: 1.0e-07
    merge_fixed_links: true
    cone_friction: true
    constraint_solver: si
  episode:
    steps: 2000
    initial_command_steps: 10
    max_yaw: 0.9
    fall_height: null
    airborne_check_from: 10
    fitness: rearmost
    touch_tolerance: 0.001
    sensor_noise: 0.0
    sensor_noise_seed: 0
    sensor_noise_redraw: false
  network:
    weight_scale: 2.0
    position_input_scale: 0.001
    heading_input: magnitude
  ga:
    population: 200
    generations: 60
    keep_fraction: 0.5
    crossover_fraction: 0.25
    tournament_size: 3
    mutations_per_genome: 7.0
    mutate_crossover_children: false
    decimals: 2
  run:
    seed: 2003
    replicates: 6
    workers: 2
    executor: local
    scheduler: null
    chunk_size: 2
    recycle_after: 5000
  record:
    champion_trajectories: changed
grid:
  controller: [decoupled, global_sensing]
rerun_steps: 5000
