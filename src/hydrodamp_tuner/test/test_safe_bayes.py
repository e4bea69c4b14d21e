"""The live fine-tuner's search on cost surfaces whose optimum is known: how much of the improvement
it finds in the episodes a machine gives, that it stays put at an optimum, and what a prior mean buys."""
import numpy as np
import pytest

from hydrodamp_tuner.extremum_seeking import GainBounds
from hydrodamp_tuner.safe_bayes import START_REPEATS, SafeBayes, model_prior

BOUNDS = [GainBounds("P", -0.3, 0.1, 0.0), GainBounds("D", -0.004, 0.004, 0.0)]
OPT = np.array([-0.12, -0.0015])
START = np.array([-0.03, 0.0005])
NOISE = 0.03


def bowl(g, opt=OPT) -> float:
    """J / J_ol: 0.35 at the optimum, 1.25 a fifth of P's range and the whole D range off it."""
    u = (np.asarray(g, float) - opt) / np.array([0.2, 0.004])
    return 0.35 + 0.9 * float(u @ u)


def search(start, episodes: int, seed: int, prior=None) -> tuple[SafeBayes, list[np.ndarray]]:
    rng = np.random.default_rng(seed)
    sb = SafeBayes(BOUNDS, start, prior)
    ran = []
    for _ in range(episodes):
        g = sb.propose()
        if g is None:
            break
        ran.append(g)
        sb.observe(g, bowl(g) + rng.normal(0.0, NOISE))
    return sb, ran


def share(sb) -> float:
    j0 = bowl(START)
    return (j0 - bowl(sb.best())) / (j0 - bowl(OPT))


@pytest.mark.parametrize("seed", [1, 2])
def test_in_27_noisy_episodes_it_finds_most_of_the_improvement(seed):
    """From a start at J/J_ol 0.63 (the optimum 0.35), noise 0.03 per episode: the start's three
    repeats and 24 searched episodes recover at least 70 % of what the optimum would give."""
    sb, ran = search(START, START_REPEATS + 24, seed)
    assert len(ran) == START_REPEATS + 24
    assert share(sb) >= 0.7
    assert np.allclose(ran[:START_REPEATS], START)       # the start first: its cost and the noise


def test_at_the_optimum_it_stays_there():
    """The extremum seeker's failure on a machine: from good gains it wandered off and ended worse.
    Started at the optimum, the model's best stays within the noise of it."""
    sb = SafeBayes(BOUNDS, OPT.copy())
    rng = np.random.default_rng(3)
    for _ in range(20):
        g = sb.propose()
        if g is None:
            break
        sb.observe(g, bowl(g) + rng.normal(0.0, NOISE))
    assert bowl(sb.best()) <= bowl(OPT) + NOISE


def test_no_candidate_beyond_the_safe_limit_of_the_model_is_run():
    """Every gains it proposes after the start have a model upper bound within the start's cost
    plus beta noise units, at the moment they are proposed."""
    sb = SafeBayes(BOUNDS, START)
    rng = np.random.default_rng(4)
    for k in range(15):
        g = sb.propose()
        if k >= START_REPEATS:
            mu, sd = sb.predict(g)
            assert mu[0] + sb.cfg.beta * sd[0] <= sb.safe_limit + 1e-9
        sb.observe(g, bowl(g) + rng.normal(0.0, NOISE))


def test_a_good_prior_mean_finds_it_in_fewer_episodes():
    """The offline model as the prior mean: with a model whose optimum is the machine's (its level
    0.1 off) three searched episodes find 90 % of the improvement; without it the search is still
    feeling its way out of the start's trust region."""
    prior = model_prior(lambda g: bowl(g) + 0.1, BOUNDS, START)
    with_prior, _ = search(START, START_REPEATS + 3, 1, prior)
    without, _ = search(START, START_REPEATS + 3, 1)
    assert share(with_prior) >= 0.9
    assert share(with_prior) > share(without) + 0.3


def test_the_model_prior_interpolates_its_grid_and_holds_its_edge_outside():
    plane = model_prior(lambda g: 1.0 + 2.0 * g[0] + 100.0 * g[1], BOUNDS, START, half_width=0.5, n=5)
    inside = np.array([[-0.05, 0.001], [0.0, -0.0005]])
    assert plane(inside) == pytest.approx(1.0 + 2.0 * inside[:, 0] + 100.0 * inside[:, 1])
    far = np.array([[-0.3, -0.004]])           # beyond the grid's half-width: its nearest corner
    corner = np.array([[-0.03 - 0.5 * 0.2, 0.0005 - 0.5 * 0.004]])
    assert plane(far) == pytest.approx(plane(corner))


def test_a_model_whose_optimum_is_the_start_does_not_hold_the_search_there():
    """A description of another structure put its optimum at the start (the offline tuner did) where
    the machine's is elsewhere: with its mean nothing but the start is safe. The search goes by the
    episodes, and as they contradict the model it is set aside: most of the improvement is found as
    without a model, where with the model's mean alone it would re-run the start forever."""
    wrong = model_prior(lambda g: bowl(g, opt=START), BOUNDS, START)
    sb, ran = search(START, START_REPEATS + 24, 1, wrong)
    assert len(ran) == START_REPEATS + 24
    assert sum(np.allclose(g, START) for g in ran) <= START_REPEATS + 2
    assert share(sb) >= 0.7
    assert not sb.use_prior


def test_the_edges_of_the_range_come_back_inside_the_bounds():
    """u = +-1 is the bound itself, not a rounding past it (the controller refuses 0.1 + 3e-17
    outside [-0.3, 0.1])."""
    sb = SafeBayes(BOUNDS, START)
    g = sb.gains_of(np.array([[1.0, 1.0], [-1.0, -1.0]]))
    assert np.all(g[0] <= [b.upper for b in BOUNDS]) and np.all(g[1] >= [b.lower for b in BOUNDS])
    assert g[0] == pytest.approx([0.1, 0.004]) and g[1] == pytest.approx([-0.3, -0.004])
