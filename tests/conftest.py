"""Shared test set-up: a headless matplotlib, figures closed after each test."""
import os

import matplotlib
import pytest

matplotlib.use("Agg")
# builds in tests are cold (a test that patches a derivation must see it run); tests of the
# cache name their own --cache-dir
os.environ["DERIVATIONS_CACHE"] = "off"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")
