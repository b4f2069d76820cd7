"""The paper's genetic algorithm (Section 4), pure numpy: truncation, tournament, one-point crossover, mutation.

A generation is a (P, L) array of genomes with known fitness. `next_generation` keeps the
`n_keep` fittest *with their fitness* (the simulation is deterministic, so they are not
re-evaluated), then appends `n_crossover` children of pairwise one-point crossings and
`n_mutants` mutated copies, parents drawn by tournament among the kept. Every random draw
comes from the generator passed in; `generation_rng` derives it from (seed, replicate,
generation), so a run's results depend on nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from bipedga.spec import GASpec


def generation_rng(seed: int, replicate: int, generation: int) -> np.random.Generator:
    """The generator for one generation of one replicate (independent streams, no shared state)."""
    return np.random.default_rng(np.random.SeedSequence([seed, replicate, generation]))


def random_genes(rng: np.random.Generator, shape: tuple[int, ...] | int, decimals: int) -> np.ndarray:
    """Uniform genes in [-1, 1], rounded (rounding keeps them inside the interval)."""
    return np.round(rng.uniform(-1.0, 1.0, shape), decimals)


def initial_population(rng: np.random.Generator, ga: GASpec, length: int) -> np.ndarray:
    return random_genes(rng, (ga.population, length), ga.decimals)


def rank(fitness: np.ndarray) -> np.ndarray:
    """Indices from fittest to least fit; ties keep population order (a stable sort)."""
    return np.argsort(-np.asarray(fitness), kind="stable")


def tournament(rng: np.random.Generator, fitness: np.ndarray, size: int, n: int) -> np.ndarray:
    """n winners, each the fittest of `size` drawn with replacement (earliest index wins ties)."""
    entrants = rng.integers(0, len(fitness), size=(n, size))
    best = np.argmax(fitness[entrants], axis=1)
    return entrants[np.arange(n), best]


@dataclass(frozen=True)
class Offspring:
    """The next generation: kept genomes first (their fitness known), then new ones to evaluate."""

    genomes: np.ndarray  # (P, L)
    kept: np.ndarray  # (n_keep,) indices into the previous generation of the kept genomes
    n_new: int
    parents: np.ndarray | None = None  # (n_new, 2) each new genome's parents, indices into the previous generation

    @property
    def new(self) -> np.ndarray:
        return self.genomes[len(self.kept):]


def next_generation(rng: np.random.Generator, genomes: np.ndarray, fitness: np.ndarray, ga: GASpec) -> Offspring:
    """Select, cross and mutate: the paper's generation step."""
    genomes = np.asarray(genomes)
    p, length = genomes.shape
    if p != ga.population:
        raise ValueError(f"population has {p} genomes, spec says {ga.population}")
    kept = rank(fitness)[: ga.n_keep]
    parents, parent_fit = genomes[kept], np.asarray(fitness)[kept]

    children = np.empty((ga.n_crossover, length))
    lineage = np.empty((ga.n_crossover + ga.n_mutants, 2), dtype=np.int64)  # indices into `parents`
    for k in range(0, ga.n_crossover, 2):
        pair = tournament(rng, parent_fit, ga.tournament_size, 2)
        a, b = parents[pair]
        cut = int(rng.integers(1, length)) if length > 1 else 0
        children[k] = np.r_[a[:cut], b[cut:]]
        children[k + 1] = np.r_[b[:cut], a[cut:]]
        lineage[k] = lineage[k + 1] = pair
    if ga.mutate_crossover_children:
        children = mutate(rng, children, ga)
    chosen = tournament(rng, parent_fit, ga.tournament_size, ga.n_mutants)
    mutants = mutate(rng, parents[chosen], ga)
    lineage[ga.n_crossover :] = chosen[:, None]
    new = np.concatenate([parents, children, mutants])
    return Offspring(new, kept, ga.n_crossover + ga.n_mutants, kept[lineage])


def mutate(rng: np.random.Generator, genomes: np.ndarray, ga: GASpec) -> np.ndarray:
    """Each gene is replaced by a new random value with probability mutations_per_genome / L."""
    out = genomes.copy()
    rate = min(1.0, ga.mutations_per_genome / out.shape[1])
    mask = rng.random(out.shape) < rate
    out[mask] = random_genes(rng, int(mask.sum()), ga.decimals)
    return out
