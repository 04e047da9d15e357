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
COARSE_SPEED = 1.0   # m/s, treadmill
COARSE_GROUP = "coarse_gait"   # the xdist group of the files below
COARSE_GAIT_FILES = {"test_gait.py", "test_gait_strategy.py", "test_planner.py", "test_planner_cache.py",
                     "test_bag_validate.py", "test_ros_conventions.py", "test_live_view.py", "test_active_bounds.py",
                     "test_cost_terms.py", "test_passive_torques.py",
                     "test_treadmill_protocols.py"}


LONGEST_FIRST = (COARSE_GROUP, "test_study.py", "test_sweep.py", "test_colcon_build.py")  # minutes each; the rest, seconds


def _group(item) -> str:
    name = item.path.name
    return COARSE_GROUP if name in COARSE_GAIT_FILES else name


def pytest_collection_modifyitems(config, items):
    """One xdist group per test file, except the files that share `coarse_gait` (one group);
    the longest groups first, so that two workers finish together (scripts/test.sh keeps this
    order: --no-loadscope-reorder)."""
    for item in items:
        item.add_marker(pytest.mark.xdist_group(_group(item)))
    rank = {group: i for i, group in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(_group(item), len(rank)))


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
    intervals with the default settings, predicted from its tracking solution; converged."""
    settings = load_gait_settings().with_overrides(intervals=COARSE_INTERVALS)
    model = settings.load_model()
    result = GaitPredictor(model, settings).predict(Surface("treadmill", COARSE_SPEED))
    assert result.measures["converged"], result.measures["status"]
    return settings, model, result
