# results/screens/screen35: the sweep file as run (experiments/sweeps/screen35.yaml at commit cd1de711cd, now
# experiments/sweeps/screen35_link_damping_0.2_0.5.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen35/sweep.yaml --out runs/sweeps/screen35
#
# The sweep file's own comment, as run:
# Screen 35 (issue 13, results/README.md section 30): link damping and how long a gait lasts.
# The late loss is a stability problem (sections 27-28): the paper's GA trades gaits that walk
# 20000 steps for faster ones that fail soon after the 2000-step evaluation, and the failures
# are sudden ends of regular gaits that a 1e-3 change of an input can move by thousands of
# steps. Link damping (PyBullet's velocity damping of every link, 0.04 by default and never
# screened) drains a perturbation's energy from every link. Global sensing without its
# positions at torque 75, the setting with the most global-sensing walkers at 300 generations
# (4 of 6, section 26), whose champions of generation 60 walk 5000 steps in 4 of 6 and 20000
# steps in 1 of 6. Control: screen 32's x 0.001 point (the same seed and budget).
# Seed 2003, population 200, 6 replicates, 60 generations; champions re-run for 5000 steps here,
# and for 20000 by results/walker_check.py --steps 20000.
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
    weight_scale: 3.0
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
  - {physics.linear_damping: 0.2, physics.angular_damping: 0.2}
  - {physics.linear_damping: 0.5, physics.angular_damping: 0.5}
rerun_steps: 5000
