"""Fixtures the lap-time tests share: the generic formula car's lap car and the small oval."""

import pytest
from lap_nlps import generic_car
from lap_tracks import small_oval


@pytest.fixture(scope="module")
def car():
    """The generic formula car's lap car (configs/cars/generic_formula.yaml)."""
    return generic_car()


@pytest.fixture(scope="module")
def oval():
    """A 490 m oval (tests/helpers/lap_tracks.py)."""
    return small_oval()
