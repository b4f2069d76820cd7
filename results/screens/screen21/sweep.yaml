# results/screens/screen21: the sweep file as run (experiments/sweeps/screen21.yaml at commit 51e9ecd32d, now
# experiments/sweeps/screen21_position_scale_x0.1_300_generations.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen21/sweep.yaml --out runs/sweeps/screen21
#
# The sweep file's own comment, as run:
# Screen 21 (issue 13, results/README.md): global sensing's position inputs on the scale of the
# evaluation, at the paper's budget. The paper's WP and FP are "proportional to position without
# further normalisation"; the constant is not given, and bipedga's default reads it as 1 (ul). At
# weight = gene x 3 a position of 5 ul drives a hidden neuron by up to 15, so by mid-evaluation the
# positions saturate the networks and the gait changes as the biped travels: under the defaults, 1
# of 6 final champions walks and 3 fall inside the 2000 steps (results/global_sensing). At x 0.1 a position of the evaluation's distance (about 10 ul) reads
# about 1, the range of every other sensor. 60-generation screens understate global sensing (its
# one walker under the defaults came at generation 267), so this runs the paper's 300.
# Control: results/global_sensing (x 1), the same seed.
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
    generations: 300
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
  network.position_input_scale: [0.1]
rerun_steps: 5000
