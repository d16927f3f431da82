import numpy as np
import pytest


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory):
    """``validate --quick`` run once per session in a fresh folder: (folder, process)."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    work = tmp_path_factory.mktemp("validate")
    env = dict(os.environ, PYTHONPATH=str(root))
    proc = subprocess.run([sys.executable, "-m", "validation", "validate", "--quick"],
                          cwd=work, env=env, capture_output=True, text=True, timeout=900)
    return work, proc
