"""The experiment's summary: which run is shown (no ROS)."""

from fgnp_evolver.experiment_summary import showcase_seed


def run(seed, fitness, contacts):
    return {'seed': seed, 'held_out': {'fitness': fitness, 'wall_contacts': contacts}}


def test_the_showcase_is_the_best_run_that_never_touched_a_wall():
    # The experiment's gnp_orbit seeds: seed 4 scores best but with 772 contact steps.
    runs = [run(0, 5262.5, 0), run(1, 83.6, 7947), run(2, 4842.2, 0), run(3, 5133.5, 0),
            run(4, 5347.7, 772)]
    assert showcase_seed(runs) == 0
    assert showcase_seed(runs[1:]) == 3


def test_without_a_clean_run_the_best_fitness_is_shown():
    assert showcase_seed([run(0, -900.0, 3), run(1, -100.0, 50), run(2, -500.0, 1)]) == 1
