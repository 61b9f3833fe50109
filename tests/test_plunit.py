"""The plunit suites beside the Prolog code (logic/*.plt), run by swipl."""
import subprocess
from pathlib import Path

import pytest

LOGIC = Path(__file__).resolve().parent.parent / "logic"


@pytest.mark.parametrize("suite", sorted(LOGIC.glob("*.plt")), ids=lambda p: p.name)
def test_plunit(suite):
    goal = f"load_test_files([]), (run_tests -> halt(0) ; halt(1))"
    p = subprocess.run(["swipl", "-q", "-g", goal, "-t", "halt(2)", str(suite.with_suffix(".pl"))],
                       capture_output=True, text=True, timeout=300, cwd=LOGIC)
    assert p.returncode == 0, p.stdout + p.stderr
