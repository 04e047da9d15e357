"""The disk cache of per-point derivatives: a second build loads them, with the same NLP to the
bit; another problem gets its own entry; a corrupt, unwritable or disabled cache only costs a build."""
from __future__ import annotations

import numpy as np
import pytest

from test_collocation import brachistochrone, coupled_problem
from treadgait_ros.collocation import Method, Transcription, require_success, solve
from treadgait_ros.collocation.point_derivatives import CACHE_ENV


@pytest.fixture
def cache(tmp_path, monkeypatch):
    folder = tmp_path / "functions"
    monkeypatch.setenv(CACHE_ENV, str(folder))
    return folder


def _evaluate(tr: Transcription, seed: int = 0):
    """grad_f, jac_g and hess_l of the NLP at a random point."""
    rng = np.random.default_rng(seed)
    nlp = tr.nlp
    w = rng.normal(size=tr.w.numel())
    lam = rng.normal(size=tr.g.numel())
    f, grad = nlp.grad_f(w, [])
    _, jac = nlp.jac_g(w, [])
    hess = nlp.hess_lag(w, [], 1.3, lam)
    return [np.asarray(ca_value.full()) for ca_value in (grad, jac, hess)]


def test_a_second_build_loads_the_same_derivatives(cache, monkeypatch):
    first = Transcription(coupled_problem(), Method("radau", 6))
    assert not first.nlp.derivatives_from_cache and len(list(cache.iterdir())) == 1
    second = Transcription(coupled_problem(), Method("radau", 6))
    assert second.nlp.derivatives_from_cache
    for a, b in zip(_evaluate(first), _evaluate(second)):
        np.testing.assert_array_equal(a, b)
    monkeypatch.setenv(CACHE_ENV, "off")
    built = Transcription(coupled_problem(), Method("radau", 6))
    assert not built.nlp.derivatives_from_cache
    for a, b in zip(_evaluate(built), _evaluate(second)):
        np.testing.assert_array_equal(a, b)
    cold, warm = (require_success(solve(coupled_problem(), Method("radau", 6))) for _ in range(2))
    assert (cold.iterations, cold.objective) == (warm.iterations, warm.objective)


def test_another_problem_gets_its_own_entry_and_the_same_point_shares_one(cache):
    Transcription(coupled_problem(), Method("radau", 6))
    Transcription(brachistochrone(), Method("radau", 6))
    assert len(list(cache.iterdir())) == 2
    # the point's function does not depend on the scheme or the mesh (they enter linearly)
    assert Transcription(brachistochrone(), Method("hermite-simpson", 9)).nlp.derivatives_from_cache
    assert len(list(cache.iterdir())) == 2


def test_a_corrupt_entry_is_built_again_and_replaced(cache):
    Transcription(coupled_problem(), Method("radau", 6))
    entry = next(cache.iterdir())
    (entry / "point_hess.casadi").write_bytes(b"not a function")
    rebuilt = Transcription(coupled_problem(), Method("radau", 6))
    assert not rebuilt.nlp.derivatives_from_cache
    assert Transcription(coupled_problem(), Method("radau", 6)).nlp.derivatives_from_cache


def test_an_unwritable_or_disabled_cache_only_costs_a_build(tmp_path, monkeypatch):
    blocker = tmp_path / "file"
    blocker.write_text("a file where the cache folder would be")
    monkeypatch.setenv(CACHE_ENV, str(blocker / "functions"))
    assert not Transcription(coupled_problem(), Method("radau", 6)).nlp.derivatives_from_cache
    monkeypatch.setenv(CACHE_ENV, "off")
    assert not Transcription(coupled_problem(), Method("radau", 6)).nlp.derivatives_from_cache
