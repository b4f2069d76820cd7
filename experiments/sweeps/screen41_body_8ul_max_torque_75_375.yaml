# Exploration after the confirmatory study (notebook section 40; decides nothing): arm 9, the body at
# Table 1's 8 ul taken as written, evolved no walker of 6 at torque ceiling 75. Its links are 5 times
# longer with the same masses, so gravity's torque about the hip is about 5 times larger while the
# ceiling is not. Is that body unwalkable here, or under-actuated? The same spec with the ceiling
# times 5 beside it at 75, on the exploration seed 2003 (not a held-out seed), 2 replicates, arm 9's
# 150 generations.
#   bipedga sweep experiments/sweeps/screen41_body_8ul_max_torque_75_375.yaml --out runs/sweeps/screen41
base: ../confirmatory/c4_body_table1_8ul.yaml
grid:
  actuator.max_torque: [75, 375]
overrides:
  name: screen41_body_8ul
  run: {seed: 2003, replicates: 2}
  ga: {generations: 150}
rerun_steps: 5000
specs: ../../results/screens/screen41/specs
