# The body and settings the existence search (studies/existence_search.py) looks for a walker on:
# the decoupled controller with weight = gene x 3 and the rearmost fitness, every other setting default.
name: existence
controller: decoupled
network:
  weight_scale: 3
episode:
  fitness: rearmost
