# Screen 23 (issue 13, results/README.md section 20): the gene -> weight scale, screened rather than
# guessed. network.weight_scale 3 was the first value tried (under the waist fitness, where x 2 and
# x 5 gave no walker in 3 replicates at population 100) and every default chosen since was chosen
# at x 3; under the rearmost fitness and torsional friction 0.2 no other scale has been run. At
# x 3 a global-sensing position of 5 ul drives a hidden neuron by up to 15, and its hidden
# neurons saturate more as the biped travels (section 13); a smaller scale weakens that and the
# recurrent loops alike. A first round at the screening budget; a scale that beats x 3 goes on to
# the paper's 300 generations for both conditions. Controls (x 3, the same seed and budget):
# screen 15b at generation 60 (decoupled, 3 of 6) and screen 16 (global sensing, 0 of 6).
# Seed 2003, population 200, 6 replicates, 60 generations.
#   bipedga sweep experiments/sweeps/screen23_weight_scale_x2_x4_by_controller.yaml --out runs/sweeps/screen23
base: ../decoupled.yaml
grid:
  controller: [decoupled, global_sensing]
  network.weight_scale: [2.0, 4.0]
# What it depends on (issue 28): no results folder keeps this screen's run; every setting of the
# defaults it was written under (commit d306de5fc6) that is no longer the default is written out in
# overrides, so that it still runs what it was written to run.
overrides:
  ga: {generations: 60}
  actuator: {max_torque: 60.0}
  network: {position_input_scale: 1.0}
rerun_steps: 5000
