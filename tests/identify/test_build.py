"""Builds on the synthetic simulator, whose posterior is known: calibration, save and
load, resuming."""

import numpy as np
import pytest

from cc_drake.identify import Identifier, IdentifyConfig, build_identifier
from cc_drake.identify.calibration import binomial_interval, coverage
from cc_drake.identify.evaluate import heldout_values
from cc_drake.identify.simulate import simulate_chunks, to_unit
from cc_drake.identify.synthetic import NOISE, SyntheticEngines

pytestmark = pytest.mark.slow

# 1000 training cubes: with 200 (maf) the 90 % intervals covered 0.74 of the held-out cubes
CONFIG = IdentifyConfig(pushes=2, design="random", profile="default", budget=2000, chunk=500)


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    return build_identifier(config=CONFIG, out=tmp_path_factory.mktemp("synthetic"),
                            engines=SyntheticEngines(), quiet=True)


@pytest.fixture(scope="module")
def heldout(built, tmp_path_factory):
    values = heldout_values(200)
    summaries, _ = simulate_chunks(tmp_path_factory.mktemp("heldout"), values, built.plans,
                                   SyntheticEngines(), chunk=200, quiet=True)
    return values, summaries


def test_intervals_cover_at_their_level_and_match_the_known_posterior(built, heldout):
    values, summaries = heldout
    draws = built.posterior.sample(summaries, 300, seed=0)
    unit = to_unit(values)
    for level in (0.5, 0.9):
        for hits in np.round(coverage(unit, draws, level) * len(unit)).astype(int):
            low, high = binomial_interval(int(hits), len(unit), 0.999)
            assert low - 0.05 <= level <= high + 0.05, (level, hits)
    # the known posterior: N(mean of the K readings, NOISE / sqrt(K)) truncated to [0, 1]
    inside = np.all((unit > 0.2) & (unit < 0.8), axis=1)
    # the 5-95 % width over 3.29: a Gaussian's standard deviation, robust to the flow's tails
    spread = np.diff(np.quantile(draws[inside], [0.05, 0.95], axis=1), axis=0)[0].mean(0) / 3.29
    # not overconfident; it is wider than the known one: 0.119-0.139 against 0.035 measured
    # on the logit axis (0.090-0.107 trained on u; docs/identify.md), so no upper bound
    np.testing.assert_array_less(0.7 * NOISE / np.sqrt(CONFIG.pushes), spread)


def test_save_and_load_give_identical_answers(built, heldout):
    loaded = Identifier.load(built.folder)
    assert loaded.config == CONFIG
    np.testing.assert_array_equal(loaded.plans, built.plans)
    for a, b in zip(built.identify_summaries(heldout[1][:5], seed=3),
                    loaded.identify_summaries(heldout[1][:5], seed=3), strict=True):
        np.testing.assert_array_equal(a.draws, b.draws)
        np.testing.assert_array_equal(a.interval90, b.interval90)


def test_resumed_build_equals_an_uninterrupted_one(built, heldout, tmp_path):
    class Stop(Exception):
        pass

    def stop_after_first(index):
        raise Stop

    with pytest.raises(Stop):
        build_identifier(config=CONFIG, out=tmp_path, engines=SyntheticEngines(), quiet=True,
                         on_chunk=stop_after_first)
    assert sorted(p.name for p in (tmp_path / "train").iterdir()) == ["chunk_000.npz"]
    assert not (tmp_path / "posterior.pt").exists()
    engines = SyntheticEngines()
    resumed = build_identifier(config=CONFIG, out=tmp_path, engines=engines, quiet=True)
    assert engines.episodes == (CONFIG.train_cubes - 500) * CONFIG.pushes  # chunk 0 reused
    for a, b in zip(built.identify_summaries(heldout[1][:5], seed=1),
                    resumed.identify_summaries(heldout[1][:5], seed=1), strict=True):
        np.testing.assert_array_equal(a.draws, b.draws)


def test_a_folder_with_another_config_is_refused(built):
    other = IdentifyConfig(pushes=2, design="random", budget=2100, chunk=500)
    with pytest.raises(ValueError, match="budget"):
        build_identifier(config=other, out=built.folder, engines=SyntheticEngines(), quiet=True)
