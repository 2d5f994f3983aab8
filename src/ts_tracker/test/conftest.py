"""Test helpers of ts_tracker: the synthetic cylinder renderer as fixtures."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pytest

from ts_tracker.synthetic import Cylinder, render_pair


@pytest.fixture
def render() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    return render_pair


@pytest.fixture
def cylinder() -> type[Cylinder]:
    return Cylinder
