# Screen 37's decoupled point (experiments/sweeps/screen37_weight_scale_x1_x2_by_controller.yaml: weight = gene x 1, torque 75),
# run at once to the paper's 300 generations (results/README.md section 32). Generation for
# generation it is the sweep point (the same science and seed), so its champions of generation
# 59 are the point's 60-generation result.
#   bipedga evolve experiments/sweeps/evolve/screen37_decoupled_weight_scale_x1_300_generations.yaml --out runs/ext/dec_w1_300
name: decoupled_weight_scale_x1_300  # was "decoupled [network.weight_scale=1]" (its sweep point's display name); the name is outside the science hash
controller: decoupled
actuator: {max_torque: 75.0}
network: {weight_scale: 1.0, position_input_scale: 0.001}
ga: {population: 200, generations: 300}
episode: {steps: 2000}
run: {seed: 2003, replicates: 6}
