"""Shared paths and helpers of the Python tests."""

import json
import pathlib

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
PINOCCHIO = REPO / "crates" / "denoc" / "tests" / "data" / "pinocchio"


def rel_dev(a, b):
    """Largest absolute difference over max(1, |a|, |b|): the Rust tests' measure."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, (a.shape, b.shape)
    scale = max(1.0, np.abs(a).max(initial=0.0), np.abs(b).max(initial=0.0))
    return float(np.abs(a - b).max(initial=0.0) / scale)


def fixtures():
    """Every committed Pinocchio 4.1.0 fixture: (name, data)."""
    files = sorted(PINOCCHIO.glob("*.json"))
    assert len(files) >= 11, f"expected the 11 Pinocchio fixtures in {PINOCCHIO}"
    return [(f.stem, json.loads(f.read_text())) for f in files]


@pytest.fixture
def rng():
    return np.random.default_rng(20261216)
