import os

import numpy as np
import pytest

# no test installs or runs the real peer SPH codes: those run in make validate; a test
# that wants a peer sets SPH_SUITE_PEERS to the fake one (fake_peers)
os.environ.setdefault("SPH_SUITE_PEERS", "none")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


def fake_peers(folder):
    """An executable that stands in for the peers' python (``fixtures/fake_peer.py``)."""
    import sys
    from pathlib import Path

    script = Path(__file__).with_name("fixtures") / "fake_peer.py"
    launcher = Path(folder) / "python"
    launcher.write_text(f'#!/bin/sh\nexec "{sys.executable}" "{script}" "$@"\n')
    launcher.chmod(0o755)
    return launcher


QUICK_TIMEOUT = 1200  # seconds: validate --quick takes about 8 minutes on one core here
_QUICK: dict = {}


def _launch_quick() -> None:
    """``validate --quick`` started in a fresh folder with the fake peer codes, its output
    in files there (a pipe would fill and stop it while the other tests run). It runs on
    one worker, one core, while the tests run on the other."""
    import subprocess
    import sys
    import tempfile
    import time
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    work = Path(tempfile.mkdtemp(prefix="sph-validate-"))
    env = dict(os.environ, PYTHONPATH=str(root), SPH_SUITE_PEERS=str(fake_peers(work)))
    with open(work / "stdout.txt", "w") as out, open(work / "stderr.txt", "w") as err:
        proc = subprocess.Popen([sys.executable, "-m", "validation", "validate", "--quick",
                                 "--workers", "1"], cwd=work, env=env, stdout=out, stderr=err)
    _QUICK.update(work=work, proc=proc, started=time.monotonic())


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    """Start the quick suite once the tests are selected, when one of them needs it, and
    move its users to the end (each file's order kept), so that it runs beside all the
    others."""
    users = [item for item in items if "quick_report" in getattr(item, "fixturenames", ())]
    if users:
        items[:] = [item for item in items if item not in users] + users
        _launch_quick()


def pytest_sessionfinish(session, exitstatus):
    """The quick suite stopped if the session ends before it, and its folder removed."""
    import shutil

    proc = _QUICK.get("proc")
    if proc is not None and proc.poll() is None:
        proc.kill()
        proc.wait()
    if "work" in _QUICK:
        shutil.rmtree(_QUICK["work"], ignore_errors=True)


@pytest.fixture(scope="session")
def quick_report():
    """``validate --quick`` run once per session in a fresh folder, with the fake peer
    codes, started at collection: (folder, the finished process)."""
    import subprocess
    import time

    if "proc" not in _QUICK:
        _launch_quick()
    proc, work = _QUICK["proc"], _QUICK["work"]
    try:
        proc.wait(timeout=max(QUICK_TIMEOUT - (time.monotonic() - _QUICK["started"]), 1))
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        pytest.fail(f"validate --quick ran past {QUICK_TIMEOUT} s")
    return work, subprocess.CompletedProcess(proc.args, proc.returncode,
                                             (work / "stdout.txt").read_text(),
                                             (work / "stderr.txt").read_text())
