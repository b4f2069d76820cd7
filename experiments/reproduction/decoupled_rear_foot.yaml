# A control, not the paper: the decoupled reproduction with one change, fitness measured at the
# rear foot instead of the waist, so that a forward fall (worth ~3.4 ul at the waist) pays almost
# nothing and only stepping advances. Same budget and seed as decoupled.yaml (results/README.md).
name: decoupled_rear_foot
controller: decoupled
ga: {population: 100, generations: 40}
episode: {fitness: rear_foot}
run: {seed: 2003, replicates: 6, workers: 2}
record: {champion_trajectories: none}
