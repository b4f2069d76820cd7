# results/screens/screen18: the sweep file as run (experiments/sweeps/screen18.yaml at commit dc21d51527, now
# experiments/sweeps/screen18_heading_input_positions_x0.001.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen18/sweep.yaml --out runs/sweeps/screen18
#
# The sweep file's own comment, as run:
# Screen 18 (issue 13, results/README.md section 9): global sensing practically without the
# position inputs, at the default torsional friction 0.2. At 0 (screens 12 and 14b) the paper's
# |Δyaw| heading gave 1 of 6 walkers with 4 twisting off, the mirrored heading 3 of 6 with none;
# at 0.2 with the paper's positions (screen 16) 0 of 6 walk and none twists. Does a foot that
# resists the pivot let global sensing walk once the positions no longer act as a clock, and does
# the heading input still matter when the foot itself stops the twist? Control: screen 16.
# Otherwise the defaults (seed 2003, population 200, 6 replicates, 60 of the 300 generations).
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
  network.heading_input: [magnitude, mirrored]
  network.position_input_scale: [0.001]
rerun_steps: 5000
