# The demo: a small decoupled run that shows fitness rising in about two minutes on 2 cores.
# Everything not written here takes its default (see `bipedga validate experiments/quick.yaml`).
name: quick
controller: decoupled
ga:
  population: 40
  generations: 25
run:
  seed: 1
  replicates: 1
  workers: 2
