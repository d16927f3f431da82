"""Where the suite's runs execute: a Dask cluster (``dask.distributed``).

By default a ``LocalCluster`` starts and stops with the command: one single-threaded
worker process per core, each advertising one ``cores`` resource. ``--scheduler ADDRESS``
(or ``$SPH_SUITE_SCHEDULER``) submits to a running scheduler instead. A job asks for as
many ``cores`` as it uses (the thread-count runs two), so a worker is never
oversubscribed; on a cluster whose workers advertise no ``cores``, jobs go anywhere.

Faults: a job whose worker is lost is run again on another worker, once. Each start
counts itself in ``<run folder>/.attempts`` (the run folders are on storage that every
worker reaches), so a third start returns ``failed`` whatever the scheduler's own
``allowed-failures``; the local cluster sets that to 1, so its scheduler gives up after
the second loss. A retried run says so in its provenance.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import secrets
import signal
import threading
from pathlib import Path

from validation.params import InputError

SCHEDULER_ENV = "SPH_SUITE_SCHEDULER"
ATTEMPTS = ".attempts"
MAX_STARTS = 2  # the first run and one retry after a lost worker


def scheduler_address(arg: str | None = None) -> str | None:
    """The scheduler to use: ``arg``, else ``$SPH_SUITE_SCHEDULER``, else None (local)."""
    return arg or os.environ.get(SCHEDULER_ENV) or None


@contextlib.contextmanager
def open_client(address: str | None, workers: int, cores_per_worker: int = 1,
                on_signal=None):
    """A ``distributed.Client``: on the scheduler at ``address``, or on a local cluster of
    ``workers`` processes with ``cores_per_worker`` cores each, closed on exit;
    ``on_signal()`` is called before the close that follows a signal."""
    import dask
    from distributed import Client, LocalCluster

    if address:
        try:
            client = Client(address, timeout="20s")
        except OSError as exc:
            raise InputError(f"--scheduler: cannot reach a Dask scheduler at {address} "
                             f"({exc})") from None
        try:
            yield client
        finally:
            client.close()
        return
    with dask.config.set({"distributed.scheduler.allowed-failures": 1,
                          "distributed.worker.daemon": False}):
        # the workers' own log lines stay out of the command's output: a run's failure comes
        # back with its result, and a heartbeat that outlives the scheduler after a signal
        # would otherwise log an error with its traceback
        with _workers_ignore_sigint():  # the command handles Ctrl-C, and ends them
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   resources={"cores": cores_per_worker},
                                   dashboard_address=":0" if _has_bokeh() else None,
                                   silence_logs=logging.CRITICAL)  # see below
        client = Client(cluster)
        try:
            if _has_bokeh():
                print(f"dask dashboard: {client.dashboard_link}", flush=True)
            yield client
        except BaseException as exc:
            if on_signal is not None and not isinstance(exc, Exception):
                on_signal()
            raise
        finally:
            client.close()
            cluster.close()


@contextlib.contextmanager
def _workers_ignore_sigint():
    """SIGINT ignored while the local workers start: they inherit it, and neither Python
    nor asyncio installs a KeyboardInterrupt handler where SIGINT is ignored, so Ctrl-C,
    which reaches the whole process group, interrupts the command alone."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


def _has_bokeh() -> bool:
    try:
        import bokeh  # noqa: F401
    except ImportError:
        return False
    return True


def advertised_cores(client) -> int:
    """The most ``cores`` that one worker of the cluster advertises (0: none does, and
    jobs are then not restricted)."""
    info = client.scheduler_info()["workers"].values()
    return int(max((w.get("resources") or {}).get("cores", 0) for w in info) if info else 0)


def explain(exc: Exception) -> Exception:
    """A lost worker in words; any other exception unchanged."""
    from distributed import KilledWorker

    if isinstance(exc, KilledWorker):
        return RuntimeError(f"its worker was lost {MAX_STARTS} times (Dask KilledWorker)")
    return exc


def _probe(path: str, token: str) -> str:
    """On a worker: read the suite's token at ``path`` and answer with a token of its own."""
    p = Path(path)
    seen = p.read_text() if p.exists() else ""
    if seen != token:
        return f"missing: read {seen!r}"
    answer = p.with_suffix(".answer")
    answer.write_text(token[::-1])
    return "ok"


def check_shared(client, folders) -> None:
    """Every worker must see ``folders`` (the run tree, the compile caches) as this
    process does: a probe file written here is read on each worker, which writes one
    back. A one-line error names the first folder that is not shared."""
    for folder in folders:
        folder = Path(folder).resolve()
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".shared-probe-{secrets.token_hex(4)}"
        token = secrets.token_hex(8)
        probe.write_text(token)
        try:
            answers = client.run(_probe, str(probe), token)
            answer = probe.with_suffix(".answer")
            bad = [w for w, a in answers.items() if a != "ok"]
            if bad or not answer.exists() or answer.read_text() != token[::-1]:
                raise InputError(f"{folder} is not shared with the Dask worker(s) "
                                 f"{', '.join(bad) or 'of this cluster'}: put it on storage "
                                 "that every worker reaches")
        finally:
            probe.unlink(missing_ok=True)
            probe.with_suffix(".answer").unlink(missing_ok=True)


def clear_attempts(jobs) -> None:
    """Forget the starts counted by an earlier command (one that was interrupted)."""
    for job in jobs:
        (Path(job.out) / ATTEMPTS).unlink(missing_ok=True)


def counted_start(out) -> int:
    """Count one more start of the job in ``out``; returns the count."""
    path = Path(out) / ATTEMPTS
    path.parent.mkdir(parents=True, exist_ok=True)
    starts = int(path.read_text() or 0) + 1 if path.exists() else 1
    path.write_text(str(starts))
    return starts


def record_retry(out, result: dict, starts: int) -> dict:
    """The result of a job that needed ``starts`` starts, its provenance saying so (also
    in its ``result.json``); the start count is removed."""
    from validation.result import write_json

    (Path(out) / ATTEMPTS).unlink(missing_ok=True)
    if starts <= 1 or result.get("reused"):
        return result
    note = f"run again after its worker was lost ({starts - 1} retry)"
    result = dict(result, provenance={**result.get("provenance", {}), "retried": note})
    on_disk = Path(out) / "result.json"
    if on_disk.exists():
        stored = json.loads(on_disk.read_text())
        stored["provenance"] = {**stored.get("provenance", {}), "retried": note}
        write_json(on_disk, stored)
    return result
