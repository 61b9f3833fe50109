import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOMAINS = ROOT / "domains"


def run_rae(*args, timeout=120):
    """Run the `rae` command; returns (exit code, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "actor", *map(str, args)], capture_output=True,
                       text=True, timeout=timeout, cwd=ROOT)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def rae():
    return run_rae
