"""The genetic algorithm on cheap numpy fitness functions: selection, crossover, mutation, elitism, seeding."""

from __future__ import annotations

import numpy as np
import pytest

from bipedga import ga
from bipedga.spec import GASpec


def sphere(genomes: np.ndarray) -> np.ndarray:
    return -np.sum((np.asarray(genomes) - 0.5) ** 2, axis=-1)


def _evolve(spec: GASpec, length: int, generations: int, seed: int = 0):
    rng = ga.generation_rng(seed, 0, 0)
    genomes = ga.initial_population(rng, spec, length)
    fitness = sphere(genomes)
    history = [(genomes, fitness)]
    for g in range(1, generations):
        off = ga.next_generation(ga.generation_rng(seed, 0, g), genomes, fitness, spec)
        # Kept genomes keep their fitness (deterministic simulation); only new ones are evaluated.
        fitness = np.concatenate([fitness[off.kept], sphere(off.new)])
        genomes = off.genomes
        history.append((genomes, fitness))
    return history


def test_population_counts_of_the_paper():
    spec = GASpec()
    assert (spec.population, spec.n_keep, spec.n_crossover, spec.n_mutants) == (200, 100, 50, 50)
    rng = np.random.default_rng(0)
    genomes = ga.initial_population(rng, spec, 60)
    off = ga.next_generation(rng, genomes, sphere(genomes), spec)
    assert off.genomes.shape == (200, 60)
    assert off.kept.shape == (100,) and len(set(off.kept.tolist())) == 100
    assert off.n_new == 100 and off.new.shape == (100, 60)


def test_initial_genes_are_uniform_rounded_and_in_range():
    spec = GASpec(population=400)
    g = ga.initial_population(np.random.default_rng(1), spec, 60)
    assert g.shape == (400, 60)
    assert g.min() >= -1 and g.max() <= 1
    np.testing.assert_array_equal(g, np.round(g, 2))
    assert len(np.unique(g)) == 201  # the whole grid -1.00, -0.99, ..., 1.00, endpoints included
    assert abs(g.mean()) < 0.02 and abs(g.std() - np.sqrt(1 / 3)) < 0.02


def test_kept_are_the_fittest_and_keep_their_fitness():
    spec = GASpec()
    rng = np.random.default_rng(2)
    genomes = ga.initial_population(rng, spec, 60)
    fitness = sphere(genomes)
    off = ga.next_generation(rng, genomes, fitness, spec)
    np.testing.assert_array_equal(off.genomes[:100], genomes[off.kept])
    assert np.array_equal(np.sort(fitness[off.kept])[::-1], np.sort(fitness)[::-1][:100])
    assert np.all(np.diff(fitness[off.kept]) <= 0)  # fittest first
    assert fitness[off.kept].min() >= np.delete(fitness, off.kept).max()


def test_rank_is_stable_on_ties():
    np.testing.assert_array_equal(ga.rank(np.array([1.0, 3.0, 1.0, 3.0, 2.0])), [1, 3, 4, 0, 2])


def _identify_crossover(child_a, child_b, parents):
    """(i, j, cut) with child_a = parents[i][:cut] + parents[j][cut:] and child_b the complement, or None."""
    length = len(child_a)
    for i, a in enumerate(parents):
        for j, b in enumerate(parents):
            for cut in range(1, length):
                if (np.array_equal(child_a, np.r_[a[:cut], b[cut:]]) and np.array_equal(child_b, np.r_[b[:cut], a[cut:]])):
                    return i, j, cut
    return None


def test_crossover_children_are_one_point_crosses_of_kept_parents():
    spec = GASpec(population=40)  # 20 kept, 10 children, 10 mutants
    rng = np.random.default_rng(3)
    genomes = rng.uniform(-1, 1, (40, 12))  # unrounded: every gene identifies its parent
    fitness = sphere(genomes)
    off = ga.next_generation(rng, genomes, fitness, spec)
    parents = off.genomes[:20]
    children = off.genomes[20:30]
    cuts = []
    for k in range(0, 10, 2):
        found = _identify_crossover(children[k], children[k + 1], parents)
        assert found is not None, f"children {k}, {k + 1} are not a one-point cross of two kept genomes"
        cuts.append(found[2])
    assert len(set(cuts)) > 1  # cut points are drawn, not fixed
    # Crossover children are not mutated: every gene comes from a kept parent at the same position.
    for c in children:
        assert all(np.isin(c[i], parents[:, i]) for i in range(12))


def test_mutants_replace_about_seven_genes_of_a_kept_parent():
    spec = GASpec()
    distances = []
    for gen in range(20):
        rng = np.random.default_rng(100 + gen)
        genomes = ga.initial_population(rng, spec, 60)
        off = ga.next_generation(rng, genomes, sphere(genomes), spec)
        parents, mutants = off.genomes[:100], off.genomes[150:]
        d = (mutants[:, None, :] != parents[None, :, :]).sum(axis=2)
        distances.extend(d.min(axis=1))
        # Each mutant is far from all but one kept genome: it is a copy of that one with a few genes replaced.
        assert np.all(np.sort(d, axis=1)[:, 1] > 30)
    mean = np.mean(distances)
    # 7 genes drawn on average; a redrawn gene equals the old one 1 time in 201.
    assert 6.5 < mean < 7.5, mean


def test_mutate_rate():
    spec = GASpec(mutations_per_genome=7)
    rng = np.random.default_rng(4)
    marked = np.full((4000, 60), 5.0)  # outside [-1, 1]: a replaced gene is visible
    out = ga.mutate(rng, marked, spec)
    changed = (out != 5.0).sum(axis=1)
    assert abs(changed.mean() - 7.0) < 0.15
    assert abs(changed.var() - 60 * (7 / 60) * (53 / 60)) < 0.6  # binomial(60, 7/60)
    new = out[out != 5.0]
    assert new.min() >= -1 and new.max() <= 1 and np.array_equal(new, np.round(new, 2))
    assert np.array_equal(marked, np.full((4000, 60), 5.0))  # the input is not modified
    high = ga.mutate(rng, marked[:10, :5], GASpec(mutations_per_genome=7))  # rate capped at 1
    assert (high != 5.0).all()


def test_new_genes_rounded_and_in_range_over_many_generations():
    history = _evolve(GASpec(population=40), 30, 25, seed=5)
    for genomes, _ in history:
        assert genomes.min() >= -1 and genomes.max() <= 1
        np.testing.assert_array_equal(genomes, np.round(genomes, 2))


def test_other_decimals():
    spec = GASpec(population=20, decimals=1)
    history = _evolve(spec, 10, 5)
    for genomes, _ in history:
        np.testing.assert_array_equal(genomes, np.round(genomes, 1))


def test_fitness_improves_and_never_drops():
    history = _evolve(GASpec(population=50), 20, 40, seed=6)
    best = np.array([f.max() for _, f in history])
    assert np.all(np.diff(best) >= 0)  # elitism
    assert best[-1] > best[0] + 0.5 * abs(best[0])  # sphere optimum is 0; random start about -2
    mean = np.array([f.mean() for _, f in history])
    assert mean[-1] > mean[0]
    # Best genome gets close to 0.5 everywhere.
    genomes, fitness = history[-1]
    assert np.abs(genomes[np.argmax(fitness)] - 0.5).mean() < 0.2


def test_selection_pressure():
    rng = np.random.default_rng(7)
    fitness = rng.normal(size=100)
    winners = ga.tournament(rng, fitness, 3, 5000)
    # The expected rank of the best of 3 uniform draws is at the 75th percentile.
    pct = (np.argsort(np.argsort(fitness))[winners] + 0.5) / 100
    assert abs(pct.mean() - 0.75) < 0.02
    assert np.all(fitness[ga.tournament(rng, fitness, 100_000, 10)] == fitness.max())  # huge tournaments pick the best


def test_same_seed_same_result_and_independent_streams():
    spec = GASpec(population=30)
    a = _evolve(spec, 20, 6, seed=8)
    b = _evolve(spec, 20, 6, seed=8)
    for (ga_, fa), (gb, fb) in zip(a, b):
        assert np.array_equal(ga_, gb) and np.array_equal(fa, fb)
    c = _evolve(spec, 20, 6, seed=9)
    assert not np.array_equal(a[-1][0], c[-1][0])
    # Each (seed, replicate, generation) has its own stream.
    draws = {key: ga.generation_rng(*key).random(4).tolist() for key in [(0, 0, 0), (0, 0, 1), (0, 1, 0), (1, 0, 0)]}
    assert len({tuple(v) for v in draws.values()}) == 4
    assert ga.generation_rng(0, 1, 2).random(4).tolist() == ga.generation_rng(0, 1, 2).random(4).tolist()


def test_population_size_mismatch_is_refused():
    spec = GASpec(population=10)
    with pytest.raises(ValueError, match="10"):
        ga.next_generation(np.random.default_rng(0), np.zeros((12, 5)), np.zeros(12), spec)
