# results/screens/screen41: the sweep file as run (experiments/sweeps/screen41_body_8ul_max_torque_75_375.yaml,
# 2026-12-22), pinned: its base (experiments/confirmatory/c4_body_table1_8ul.yaml with the run's overrides
# folded in) is written out in full under spec:, and each point must resolve to its stored spec in specs/,
# so no change of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen41/sweep.yaml --out runs/sweeps/screen41
pinned: true
specs: specs
spec:
  name: screen41_body_8ul
  controller: decoupled
  body:
    segment_length: 8.0
    socket_radius: 0.2
    socket_mass: 1.0
    knee_height: 8.2
    hip_separation: 8.0
    foot_radius: 0.4
    foot_length: 0.8
    foot_mass: 1.0
    radius_range:
    - 0.04
    - 0.16
    mass_range:
    - 0.1
    - 0.4
    hip_pitch_range:
    - -0.4487989505128276
    - 0.4487989505128276
    hip_roll_range:
    - -0.2617993877991494
    - 0.2617993877991494
    knee_range:
    - -1.5707963267948966
    - 0.0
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
    weight_scale: 1.0
    position_input_scale: 0.001
    heading_input: magnitude
  ga:
    population: 200
    generations: 150
    keep_fraction: 0.5
    crossover_fraction: 0.25
    tournament_size: 3
    mutations_per_genome: 7.0
    mutate_crossover_children: false
    decimals: 2
  run:
    seed: 2003
    replicates: 2
    workers: 2
    executor: local
    scheduler: null
    chunk_size: 2
    recycle_after: 5000
  record:
    champion_trajectories: changed
grid:
  actuator.max_torque: [75, 375]
rerun_steps: 5000
