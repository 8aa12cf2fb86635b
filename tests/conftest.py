import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).parent))

import rbla_sweep as rs  # noqa: E402


@pytest.fixture(scope="session")
def udds() -> rs.Cycle:
    return rs.Cycle.builtin("udds")


@pytest.fixture(scope="session")
def hwfet() -> rs.Cycle:
    return rs.Cycle.builtin("hwfet")
