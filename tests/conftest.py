import os

# pytest runs the suite on every core (pytest-xdist, `-n auto` in pyproject.toml), one test per
# worker. An OpenMP thread that spins while it waits takes its time slice from the other worker's
# test; PASSIVE makes it sleep instead. Set before the core (and its OpenMP runtime) is loaded;
# results do not depend on it, only the waiting does.
os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import pytest  # noqa: E402

from sphstudy import _core  # noqa: E402


@pytest.fixture(autouse=True)
def _restore_threads():
    """Tests that change the thread count must not leak it into the next test."""
    before = _core.get_max_threads()
    yield
    _core.set_num_threads(before)


@pytest.fixture
def assert_resume_repeats():
    """Checks that a run resumed from a state() repeats the uninterrupted one bit for bit:
    `assert_resume_repeats(sim)` steps sim, saves, steps on, resumes a copy and compares."""
    import numpy as np

    from sphstudy.simulation import Simulation

    def check(sim, before: int = 10, after: int = 20) -> None:
        for _ in range(before):
            sim.step()
        state = sim.state()
        for _ in range(after):
            sim.step()
        resumed = Simulation(sim.scene, threads=1, state=state)
        for _ in range(after):
            resumed.step()
        a, b = np.argsort(sim.ids), np.argsort(resumed.ids)
        for field in ("positions", "velocities", "pressure"):
            np.testing.assert_array_equal(getattr(sim, field)[a], getattr(resumed, field)[b], err_msg=field)

    return check
