"""A peer code's run seen through a case's own probes: the fluid states the peer sends
at the probes' sample times are fed to the probes as a simulation of this suite would
feed them, and the last state is what the case's metrics read at the end.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from validation.probes import AtTimes, Damping, Series, StopWhen


@dataclass
class State:
    """The fluid state of one sample, in the arrays a case's probes and metrics read."""

    x: np.ndarray
    v: np.ndarray
    rho: np.ndarray
    p: np.ndarray
    m: np.ndarray


@dataclass
class PeerScheme:
    """What a case asks of a simulation's scheme: its name (the counterpart's) and the
    kernel support radius."""

    name: str
    cutoff: float


@dataclass
class Replayed:
    """A stand-in for :class:`sph.simulation.Simulation` over a peer's samples."""

    t: float
    dt: float
    nf: int
    state: State
    scheme: PeerScheme


def sample_times(probes, t_end: float) -> list:
    """Every time a probe of ``probes`` samples by ``t_end``: a series' multiples of its
    interval (from 0), the times of an ``AtTimes`` probe, and the end."""
    times = {0.0, float(t_end)}
    for probe in probes:
        if isinstance(probe, Series):
            n = int(np.floor(t_end / probe.interval + 1e-9))
            times.update(float(k * probe.interval) for k in range(n + 1))
        elif isinstance(probe, AtTimes):
            times.update(float(t) for t in probe.times if t <= t_end)
    return sorted(times)


def replayable(probes) -> bool:
    """Whether every probe of a set-up can be fed from a peer's samples (or is a damping
    the peer applies itself, or an early stop, which a peer does not take: it runs to
    the time cap)."""
    return all(isinstance(p, (Series, AtTimes, Damping, StopWhen)) for p in probes)


HEAD = 5  # t, dt, final, rows, columns


def _exactly(pipe, n: int) -> bytes | None:
    data = pipe.read(n)
    return data if data is not None and len(data) == n else None


def _read(pipe):
    """(header, rows) of the next sample, or (None, None) at the end of the pipe."""
    raw = _exactly(pipe, HEAD * 8)
    if raw is None:
        return None, None
    head = np.frombuffer(raw, dtype=np.float64)
    rows, cols = int(head[3]), int(head[4])
    body = _exactly(pipe, rows * cols * 8)
    if body is None:
        return None, None
    return head, np.frombuffer(body, dtype=np.float64).reshape(rows, cols)


def replay(pipe, dim: int, probes: list, scheme: PeerScheme,
           nf: int | None = None) -> Replayed | None:
    """Feed each sample read from ``pipe`` to ``probes`` (a damping among them is the
    peer's to apply); the ``dim``-dimensional simulation as
    the last sample left it (None when the peer sent none). Each sample is a header
    [t, dt, final, rows, columns] and the fluid's rows x, v (one column per axis), rho,
    p, m, all float64; the final sample is the state where the run ended. The first
    ``nf`` rows (all when None) are the case's fluid, any after them a surrounding
    phase that the peer needed."""
    sim, probes = None, [p for p in probes if not isinstance(p, (Damping, StopWhen))]
    while True:
        head, data = _read(pipe)
        if head is None:
            return sim
        state = State(x=data[:, :dim].copy(), v=data[:, dim:2 * dim].copy(),
                      rho=data[:, 2 * dim].copy(), p=data[:, 2 * dim + 1].copy(),
                      m=data[:, 2 * dim + 2].copy())
        sim = Replayed(t=float(head[0]), dt=float(head[1]), nf=len(data) if nf is None
                       else nf, state=state,
                       scheme=scheme)
        for probe in probes:  # the final state too: a probe takes a time only once
            probe(sim)
