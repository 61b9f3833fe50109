"""rae bench ipc: the agile score, and a run over a small benchmark tree."""
import math
import shutil

import pytest

from actor.bench import agile, bench_ipc, summary
from conftest import DOMAINS


def test_agile_score():
    assert agile(None) == 0.0
    assert agile(0.5) == 1.0
    assert agile(1800) == pytest.approx(0.0)
    assert agile(30) == pytest.approx(1 - math.log(30) / math.log(1800))


def test_bench_over_a_small_tree(tmp_path):
    d = tmp_path / "Tiny"
    d.mkdir()
    shutil.copy(DOMAINS / "hddl" / "tiny_domain.hddl", d / "domain.hddl")
    shutil.copy(DOMAINS / "hddl" / "tiny_problem.hddl", d / "p01.hddl")
    # without the link from a to b there is no plan
    text = (DOMAINS / "hddl" / "tiny_problem.hddl").read_text()
    assert "(link a b)" in text
    (d / "p02.hddl").write_text(text.replace("(link a b)", ""))
    lines = []
    rows = bench_ipc(tmp_path, 20, tmp_path / "out.csv", 1, 2.0, None, lines.append)
    assert [r["problem"] for r in rows] == ["p01.hddl", "p02.hddl"]
    assert rows[0]["status"] == "solved" and rows[0]["valid"] is True
    assert rows[0]["score"] == 1.0 and rows[0]["length"] > 0
    assert rows[1]["status"] == "no_plan" and rows[1]["score"] == 0.0
    assert (tmp_path / "out.csv").read_text().startswith("domain,problem,status")
    assert "Tiny" in summary(rows)
