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


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory):
    """``validate --quick`` run once per session in a fresh folder, with the fake peer
    codes: (folder, process)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    work = tmp_path_factory.mktemp("validate")
    env = dict(os.environ, PYTHONPATH=str(root), SPH_SUITE_PEERS=str(fake_peers(work)))
    proc = subprocess.run([sys.executable, "-m", "validation", "validate", "--quick"],
                          cwd=work, env=env, capture_output=True, text=True, timeout=900)
    return work, proc
