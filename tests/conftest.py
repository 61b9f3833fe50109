import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOMAINS = ROOT / "domains"


def plan_both_ways(domain, problem, task, **off):
    """An example domain (and problem) planned for `task` as it is and with
    the options `off` (a feature turned off, to compare): both results."""
    from actor import load_domain
    dom = load_domain(DOMAINS / domain, DOMAINS / problem if problem else None)
    return dom.plan(task), dom.plan(task, **off)


def run_rae(*args, timeout=120):
    """Run the `rae` command; returns (exit code, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "actor", *map(str, args)], capture_output=True,
                       text=True, timeout=timeout, cwd=ROOT)
    return p.returncode, p.stdout, p.stderr


@pytest.fixture
def rae():
    return run_rae
