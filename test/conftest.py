"""Shared fixtures: where the repository and the machine's ../shared folder are, and one coarse
gait solve for every test file that only needs some converged gait.

Under pytest-xdist (scripts/test.sh runs two workers) each test file stays on one worker, so its
module fixtures are computed once; the files that share `coarse_gait` stay together.
"""
import os
from pathlib import Path

import pytest

from treadgait_ros.problems.gait_prediction import GaitPredictor
from treadgait_ros.problems.surface import Surface
from treadgait_ros.problems.gait_settings import load_gait_settings
from treadgait_ros.settings import layered_parameters

REPO = Path(__file__).resolve().parents[1]
# no background compiles of every problem the suite builds (test_compiled_functions turns them on)
os.environ.setdefault("TREADGAIT_COMPILE", "off")
COARSE_INTERVALS = 8
# config/gait.yaml on the bundled model unedited: the settings of coarse_gait, and the --config
# and gait_config of the CLI calls and nodes that use it (the file says why)
UNEDITED_CONFIG = REPO / "config" / "unedited_model.yaml"
COARSE_SPEED = 1.0   # m/s, treadmill
# the test files of minutes, longest first (as measured on 2026-12-24): scripts/test.sh runs each
# file on one worker (--dist loadfile) in this order, so that the two workers finish together;
# the session fixtures below are solved once a worker. (xdist's loadgroup, which shared them
# between files, groups nothing under pytest 9.2: pytest-xdist issue 1386.)
LONGEST_FIRST = ("test_gait_strategy.py", "test_sweep.py", "test_validation.py", "test_treadmill_protocols.py",
                 "test_planner.py", "test_gait.py", "test_study.py", "test_cost_terms.py", "test_colcon_build.py")


def pytest_collection_modifyitems(config, items):
    """The files of LONGEST_FIRST first, in its order; the rest (seconds each) after them."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))


@pytest.fixture(scope="session")
def repo() -> Path:
    """The repository root."""
    return REPO


@pytest.fixture(scope="session")
def shared() -> Path:
    """../shared beside the repository (tests only; the product bundles what it needs)."""
    path = REPO.parent / "shared"
    if not path.is_dir():
        pytest.skip("../shared is not on this machine")
    return path


def unedited_settings():
    """config/gait.yaml with config/unedited_model.yaml laid over it: the bundled model unedited."""
    return load_gait_settings(layered_parameters(UNEDITED_CONFIG, "gait.yaml", "treadgait_gait"))


def paper_settings():
    """config/gait.yaml with config/paper_gait.yaml laid over it (the paper's bounds, effort alone)."""
    return load_gait_settings(layered_parameters("paper_gait.yaml", "gait.yaml", "treadgait_gait"))


@pytest.fixture(scope="session")
def paper_gait():
    """(settings, model, GaitResult) as coarse_gait, on the paper's problem (paper_settings):
    the effort-only optimum that tests of the other cost terms start from."""
    settings = paper_settings().with_overrides(intervals=COARSE_INTERVALS)
    model = settings.load_model()
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED))
    assert result.measures["converged"], result.measures["status"]
    return settings, model, result


@pytest.fixture(scope="session")
def coarse_gait():
    """(settings, model, GaitResult): treadmill at COARSE_SPEED m/s on COARSE_INTERVALS mesh
    intervals with the default settings on the bundled model unedited (unedited_settings),
    predicted from its tracking solution; converged."""
    settings = unedited_settings().with_overrides(intervals=COARSE_INTERVALS)
    model = settings.load_model()
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED))
    assert result.measures["converged"], result.measures["status"]
    return settings, model, result
