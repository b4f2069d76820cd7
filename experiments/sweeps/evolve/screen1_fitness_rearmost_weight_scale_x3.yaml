# Screen 1 (issue 13): does the fitness point (waist vs the feet's mean) and the gene->weight
# scale decide whether walking evolves? Population 200 (the paper's), 50 generations, 3 replicates.
# What it depends on (issue 28): every setting of the defaults it was written under (commit 3ea2b6e:
# separate leg links, torque 45, positions x 1, no torsional friction) that is no longer the default is
# written out below. Screen 1's kept runs (feet x 3, rearmost x 3) and their resolved specs: results/screens/screen1.
name: s1_rearmost_x3
controller: decoupled
network:
  weight_scale: 3
  position_input_scale: 1.0
episode:
  fitness: rearmost
ga:
  population: 200
  generations: 50
run:
  seed: 7
  replicates: 3
actuator:
  max_torque: 45.0
physics:
  spinning_friction: 0.0
  merge_fixed_links: false
