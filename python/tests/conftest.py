"""Shared paths of the tests."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture
def root() -> Path:
    """The repository's root (problem files, .nl files)."""
    return ROOT
