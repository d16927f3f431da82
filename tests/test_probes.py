"""A probe at a given time is taken whenever the run loop counts that time as reached:
the loop stops at t_end (1 - 1e-12), so a profile at t_end must be sampled even when the
last step lands 1e-12 of t_end short of it (as a finer Poiseuille run's did, at
t_end = 1.5)."""

import pytest

from sph.simulation import reached
from validation.probes import AtTimes, Series

pytestmark = pytest.mark.unit


class _Sim:
    def __init__(self, t):
        self.t = t


@pytest.mark.parametrize("t_end", (1.5, 0.178, 40.0))
def test_a_probe_at_t_end_is_taken_wherever_the_loop_stops(t_end):
    last = t_end * (1 - 1e-12) * (1 + 1e-16)  # just where the loop stops
    assert last < t_end and reached(last, t_end)
    probe = AtTimes("p", lambda sim: sim.t, [t_end])
    probe(_Sim(last))
    assert t_end in probe.samples
    assert not reached(t_end * (1 - 1e-9), t_end)


def test_a_series_samples_on_its_interval_to_the_same_round_off():
    s = Series("s", lambda sim: sim.t, 0.5)
    for t in (0.0, 0.25, 0.5 - 1e-13, 0.75, 1.5 * (1 - 1e-12)):
        s(_Sim(t))
    assert s.t == [0.0, 0.5 - 1e-13, 1.5 * (1 - 1e-12)]
