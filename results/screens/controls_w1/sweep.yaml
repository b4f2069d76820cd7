# results/screens/controls_w1: the sweep file as run (experiments/sweeps/controls.yaml at commit d6b6bc151f, now
# experiments/sweeps/controls_wiring_by_controller.yaml), pinned: its base is written out in full under spec: (every field,
# the run's overrides folded in), and each point must resolve to its stored spec in specs/, so no change
# of defaults can change what it runs. Re-makes the folder's points bit for bit:
#   bipedga sweep results/screens/controls_w1/sweep.yaml --out runs/sweeps/controls_w1
#
# The sweep file's own comment, as run:
# The paper's controls under the defaults chosen by issue 13 (results/README.md): the monolithic
# network of ref. [9], two shared-weight networks that each see both legs (the Discussion's
# "both sides"), and the decoupled network with explicit contralateral connections. Do walkers
# need the decoupling, or do the other wirings walk as often?
# Seed 2003, population 200, 6 replicates, 150 of the paper's 300 generations: under weight = gene
# (the default since 2026-12-20) the first 50-55 generations are the airborne plateau (results/README.md
# section 32), so 60 would measure the plateau rather than the wiring. Control: results/decoupled's
# run at generation 150 (its evolution files, runs/ext/dec_w1_300, classed by results/champions_at.py
# at 149: 6 of 6 walk 5000 steps).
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
    replicates: 6
    workers: 2
    executor: local
    scheduler: null
    chunk_size: 2
    recycle_after: 5000
  record:
    champion_trajectories: changed
grid:
  controller: [monolithic, both_sides, coupled]
rerun_steps: 5000
