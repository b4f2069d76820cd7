# results/screens/screen39: the sweep file as run (experiments/sweeps/screen39.yaml at commit 57fa5bf571, now
# experiments/sweeps/screen39_weight_scale_x1_max_torque_60.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen39/sweep.yaml --out runs/sweeps/screen39
#
# The sweep file's own comment, as run:
# Screen 39 (issue 13, results/README.md section 33): does weight = gene x 1 need torque 75?
# Torque 75 became the working ceiling for global sensing with weight x 3 (section 19: at 60 its
# populations fall inside the evaluation); the defaults keep 60 as nearer the paper's "relatively
# low". Screen 37 found robust, paper-speed global-sensing walkers at x 1 and torque 75. If x 1
# walks at 60 too, the defaults can change the weight scale alone (and global sensing's positions).
# Global sensing, positions x 0.001, weight x 1, torque 60. Control: screen 37's x 1 point at 75
# (runs/ext/gs_w1_300, generation 59). Seed 2003, population 200, 6 replicates, 60 generations.
pinned: true
specs: specs
spec:
  name: global_sensing
  controller: global_sensing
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
    max_torque: 60.0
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
    weight_scale: 1.0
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
points:
  - {actuator.max_torque: 60.0}
rerun_steps: 5000
