# Screen 13 (issue 13, results/README.md): global sensing's position inputs x 1/3, which undoes
# the x 3 weight scale for them alone (a position of p ul enters a hidden neuron with up to p,
# as with weight = gene). Between screen 9 (x 1) and screen 10 (x 0.1); otherwise the same
# (τ_max 60, seed 2003, 6 replicates, 60 generations).
#   bipedga sweep experiments/sweeps/screen13.yaml --out runs/sweeps/screen13
base: ../global_sensing.yaml
grid:
  network.position_input_scale: [0.333333]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
