# results/screens/screen24: the sweep file as run (experiments/sweeps/screen24.yaml at commit c4c7c32744, now
# experiments/sweeps/screen24_position_scale_x3_x10.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/screen24/sweep.yaml --out runs/sweeps/screen24
#
# The sweep file's own comment, as run:
# Screen 24 (issue 13, results/README.md section 17): the constant of global sensing's position
# inputs, above 1. The paper's WP and FP are "proportional to position without further
# normalization": the constant is open, and bipedga reads it as 1 (x 0.001, 0.1 and 1/3 are
# screened: sections 5, 9 and 14). results/position_clock.py shows that under the defaults the
# non-walking champions are tuned to the exact positions they saw: with the inputs x 0.9 or x 1.1
# (nothing else changed) all 10 of their re-runs end sooner (steps 701-1764, against 1516-2778 at
# x 1), while the one walker completes 5000 steps from x 0.8 to x 1.1. With a large constant a position
# saturates any neuron it feeds within the first ul of travel, so it cannot serve as a clock, and
# only a weighted difference FP - WP (the phase of the gait, the paper's stated purpose for them)
# stays informative. A first round at the screening budget. Controls: screen 16 (x 1, 0 of 6 at
# 60 generations) and screen 15b at generation 60 (decoupled, 3 of 6).
# Seed 2003, population 200, 6 replicates, 60 generations.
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
  network.position_input_scale: [3.0, 10.0]
rerun_steps: 5000
