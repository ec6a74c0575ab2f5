"""Fixtures of the refine tests."""

import pytest


@pytest.fixture(scope="session")
def refine_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("refine")
