# results/screens/screen13: the sweep file as run (experiments/sweeps/screen13.yaml at commit d642be39ce, now
# experiments/sweeps/screen13_position_scale_x0.333.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen13/sweep.yaml --out runs/sweeps/screen13
#
# The sweep file's own comment, as run:
# Screen 13 (issue 13, results/README.md): global sensing's position inputs x 1/3, which undoes
# the x 3 weight scale for them alone (a position of p ul enters a hidden neuron with up to p,
# as with weight = gene). Between screen 9 (x 1) and screen 10 (x 0.1); otherwise the same
# (τ_max 60, seed 2003, 6 replicates, 60 generations).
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
    spinning_friction: 0.0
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
    weight_scale: 3.0
    position_input_scale: 1.0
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
  network.position_input_scale: [0.333333]
rerun_steps: 5000
