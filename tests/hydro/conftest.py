"""Helpers for the hydro-harness tests."""

import pytest


@pytest.fixture(scope="session")
def validation():
    """The validation package (installed as ``coolkit.validation``)."""
    import coolkit.validation

    return coolkit.validation
