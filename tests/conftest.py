import pytest

from sphstudy import _core


@pytest.fixture(autouse=True)
def _restore_threads():
    """Tests that change the thread count must not leak it into the next test."""
    before = _core.get_max_threads()
    yield
    _core.set_num_threads(before)
