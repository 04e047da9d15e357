"""Shared fixtures: where the repository and the machine's ../shared folder are."""
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]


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
