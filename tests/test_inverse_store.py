"""The cheaper imitation step changes no result: fit_regression's weights are the old loop's bit
for bit, and a run that loads its inverse model from the store scores exactly as one fitting it."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest
import torch

from xdio_bench.evaluation import inverse_store, protocol
from xdio_bench.evaluation.bco import BCOConfig
from xdio_bench.methods import resolve_method
from xdio_bench.regression import MLP, fit_regression
from xdio_bench.tasks import get_task

TINY = BCOConfig(exploration_steps=600, inverse_steps=40, policy_steps=30, eval_episodes=2)


def reference_fit_regression(x, y, hidden, steps, lr, batch_size, rng):
    """fit_regression as every shipped result was computed (before the faster loop)."""
    torch.manual_seed(int(rng.integers(2**62)))
    model = MLP(x.shape[1], y.shape[1], hidden, x.mean(0), x.std(0))
    optimiser = torch.optim.Adam(model.parameters(), lr=lr)
    schedule = torch.optim.lr_scheduler.MultiStepLR(optimiser, [int(steps * 2 / 3)], 0.1)
    xt, yt = torch.as_tensor(x, dtype=torch.float32), torch.as_tensor(y, dtype=torch.float32)
    for _ in range(steps):
        idx = torch.as_tensor(rng.integers(0, len(x), min(batch_size, len(x))))
        loss = ((model(xt[idx]) - yt[idx]) ** 2).mean()
        optimiser.zero_grad()
        loss.backward()
        optimiser.step()
        schedule.step()
    model.eval()
    return model


@pytest.mark.parametrize("n,hidden,steps", [(2000, (32, 32), 1300), (100, (8,), 7), (40, (16, 16), 3), (50, (8,), 1)])
def test_fit_regression_gives_the_old_loops_weights_bit_for_bit(n, hidden, steps):
    # steps > the index chunk (1000) crosses a chunk boundary; n < batch size draws whole-data batches
    torch.set_num_threads(1)
    g = np.random.default_rng(1)
    x, y = g.normal(size=(n, 6)) * 3 + 1, g.normal(size=(n, 2))
    old_rng, new_rng = np.random.default_rng(7), np.random.default_rng(7)
    old = reference_fit_regression(x, y, hidden, steps, 1e-3, 256, old_rng)
    new = fit_regression(x, y, hidden, steps, 1e-3, 256, new_rng)
    for (name, a), b in zip(old.state_dict().items(), new.state_dict().values()):
        assert torch.equal(a, b), name
    assert old_rng.integers(2**62) == new_rng.integers(2**62)  # the stream continues where it did


@pytest.fixture
def store(tmp_path):
    protocol._INVERSE_CACHE.clear()
    protocol.use_inverse_store(tmp_path / "inverse")
    yield tmp_path / "inverse"
    protocol.use_inverse_store(None)
    protocol._INVERSE_CACHE.clear()


def _returns(method="moment-matching", task="D-R2R", config=TINY):
    protocol._INVERSE_CACHE.clear()  # as a fresh process would
    result = protocol.run(resolve_method(method), task, 0, config=config)
    assert result.status == "ok", result.error
    return {s: r["returns"] for s, r in result.inference.items()}


def test_a_run_using_a_stored_inverse_model_scores_as_one_fitting_it(store):
    protocol.use_inverse_store(None)
    fitted = _returns()
    protocol.use_inverse_store(store)
    first = _returns()  # fits and stores it
    (path,) = store.glob("Reacher2/seed-0-*.safetensors")
    stamp = path.stat().st_mtime_ns
    loaded = _returns()  # loads it
    assert fitted == first == loaded  # per-episode returns, bit for bit
    assert path.stat().st_mtime_ns == stamp  # read, not rewritten
    # another reacher task of the same seed shares the agent's model: still one file
    _returns(task="V-R2R")
    assert list(store.glob("Reacher2/*")) == [path]


def test_other_budgets_are_another_stored_model(store):
    _returns()
    _returns(config=dataclasses.replace(TINY, inverse_steps=41))
    assert len(list(store.glob("Reacher2/seed-0-*.safetensors"))) == 2


@pytest.mark.parametrize("damage", ["truncate", "flip-a-weight", "other-key", "garbage"])
def test_a_damaged_stored_model_is_named_in_one_line_and_fitted_again(store, damage):
    expected = _returns()
    (path,) = store.glob("Reacher2/*.safetensors")
    payload = bytearray(path.read_bytes())
    if damage == "truncate":
        payload = payload[: len(payload) // 2]
    elif damage == "flip-a-weight":
        payload[-3] ^= 0x40
    elif damage == "other-key":
        # the key as the header holds it (JSON inside JSON); same length, so the file still parses
        payload = bytearray(payload.replace(b'\\"seed\\": 0', b'\\"seed\\": 1', 1))
        assert bytes(payload) != path.read_bytes()
    else:
        payload = bytearray(b"not a safetensors file")
    path.write_bytes(bytes(payload))
    with pytest.warns(inverse_store.InverseStoreWarning) as caught:
        again = _returns()
    (warning,) = caught
    message = str(warning.message)
    assert str(path) in message and "\n" not in message and "fitting it again" in message
    assert again == expected
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # rewritten whole: the next run loads it without a word
        assert _returns() == expected


def test_bco_alpha_on_a_stored_model_explores_the_same_data_again(store):
    alpha = dataclasses.replace(TINY, alpha_iterations=1, alpha_steps=100)
    task = get_task("D-R2R")
    fitted = protocol.inverse_model_for(task, 0, alpha)
    protocol._INVERSE_CACHE.clear()
    loaded = protocol.inverse_model_for(task, 0, alpha)
    assert loaded.data is None  # not stored; re-explored on demand
    for a, b in zip(dataclasses.astuple(fitted.transitions()), dataclasses.astuple(loaded.transitions())):
        assert np.array_equal(a, b)
    protocol.use_inverse_store(None)
    fresh = _returns(config=alpha)
    protocol.use_inverse_store(store)
    assert _returns(config=alpha) == fresh


def test_ray_order_puts_distinct_inverse_models_first():
    from xdio_bench.experiments.executor import _order
    from xdio_bench.experiments.suites import make_unit

    units = [make_unit(m, t, s, {}) for m in ("cca", "xdio") for t in ("D-R2R", "M-A2A") for s in (0, 1)]
    inverse = [(get_task(u.task).agent, u.seed) for u in _order(units, interleave=True)]
    assert len(set(inverse[:4])) == 4  # one run of each of the 4 inverse models first
    side_by_side = [(get_task(u.task).agent, u.seed) for u in _order(units)]
    assert side_by_side == sorted(side_by_side)


def test_an_unwritable_inverse_store_warns_and_the_run_goes_on(tmp_path):
    blocked = tmp_path / "inverse"
    blocked.write_text("a file where the store's folder should be")
    protocol.use_inverse_store(blocked)
    try:
        with pytest.warns(inverse_store.InverseStoreWarning, match="inverse model not stored"):
            returns = _returns()
    finally:
        protocol.use_inverse_store(None)
    assert returns == _returns()
