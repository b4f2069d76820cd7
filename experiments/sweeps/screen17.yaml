# Screen 17 (issue 13, results/README.md section 7): selection that sees robustness, a named option
# beyond the paper. The evolved walkers are fragile (section 7: a sensor noise of 0.02 stops 4 of 10
# re-runs of results/decoupled's walker) and results/decoupled lost 3 of 4 walkers between
# generations 200 and 300 to champions that gain 0.1 ul inside the 2000 steps and fail after step
# 3800. With episode.sensor_noise every evaluation senses through one fixed noise stream (std 0.02,
# 1 % of a sensor's range). Control: results/decoupled's generation-59 champions (4 of 6 walkers).
# The sweep re-runs champions with the spec's own noise (the world they were evolved in); the
# notebook adds re-runs without it.
#   bipedga sweep experiments/sweeps/screen17.yaml --out runs/sweeps/screen17
base: ../decoupled.yaml
grid:
  episode.sensor_noise: [0.02]
overrides:
  ga: {generations: 60}
rerun_steps: 5000
