# results/screens/screen25: the sweep file as run (experiments/sweeps/screen25.yaml at commit af2383c3c6, now
# experiments/sweeps/screen25_max_torque_75_90_by_controller.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen25/sweep.yaml --out runs/sweeps/screen25
#
# The sweep file's own comment, as run:
# Screen 25 (issue 13, results/README.md section 17): torque ceilings above 60. The default
# actuator.max_torque 60 [U] is the least ceiling of those screened at which walkers evolved
# (screens 4 and 8: 30, 45, 50, 55 gave 0-1 of 6, 60 gave 4 of 6) and about the least at which
# the stance hip roll can carry the body on one leg (about 57 is needed). No ceiling above 60 has
# been run. A gait on a body at the edge of what it can carry may be what makes the champions so
# fragile (they fall inside or just after the evaluation, and 10 of 10 end sooner when the
# position inputs change by a tenth: results/position_clock.py). The paper says only
# "relatively low". Both conditions, a first round at the screening budget. Controls (x 60, the
# same seed and budget): screen 15b at generation 60 (decoupled, 3 of 6) and screen 16 (global
# sensing, 0 of 6). Seed 2003, population 200, 6 replicates, 60 generations.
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
  controller: [decoupled, global_sensing]
  actuator.max_torque: [75.0, 90.0]
rerun_steps: 5000
