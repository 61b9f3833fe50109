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


@pytest.mark.parametrize("backend", ["prolog", "asp"])
def test_bench_over_a_small_tree(tmp_path, backend):
    d = tmp_path / "Tiny"
    d.mkdir()
    shutil.copy(DOMAINS / "hddl" / "tiny_domain.hddl", d / "domain.hddl")
    shutil.copy(DOMAINS / "hddl" / "tiny_problem.hddl", d / "p01.hddl")
    # without the link from a to b there is no plan
    text = (DOMAINS / "hddl" / "tiny_problem.hddl").read_text()
    assert "(link a b)" in text
    (d / "p02.hddl").write_text(text.replace("(link a b)", ""))
    lines = []
    rows = bench_ipc(tmp_path, 20, tmp_path / "out.csv", 1, 2.0, None, lines.append, backend)
    assert [r["problem"] for r in rows] == ["p01.hddl", "p02.hddl"]
    assert rows[0]["status"] == "solved" and rows[0]["valid"] is True
    assert rows[0]["score"] == 1.0 and rows[0]["length"] > 0
    # clingo: refuted at the horizon every plan fits in (step_bound)
    assert rows[1]["status"] == "no_plan"
    assert rows[1]["score"] == 0.0
    assert (tmp_path / "out.csv").read_text().startswith("domain,problem,status")
    assert "Tiny" in summary(rows)


def test_the_competitions_layouts_are_paired(tmp_path):
    # one domain per problem (domains/dfile01 for problems/pfile01, or
    # pfile02-domain beside pfile02), HDDL in .pddl files, and a problem with
    # no domain of its own, reported rather than skipped
    from actor.bench import problems
    dom, prob = DOMAINS / "hddl" / "tiny_domain.hddl", DOMAINS / "hddl" / "tiny_problem.hddl"
    a, b = tmp_path / "A", tmp_path / "B"
    for sub in (a / "domains", a / "problems", b):
        sub.mkdir(parents=True)
    shutil.copy(dom, a / "domains" / "dfile01.hddl")
    shutil.copy(dom, a / "domains" / "dfile02.hddl")
    shutil.copy(prob, a / "problems" / "pfile01.hddl")
    shutil.copy(prob, a / "problems" / "pfile02.hddl")
    shutil.copy(dom, b / "p07-domain.pddl")
    shutil.copy(prob, b / "p07.pddl")
    shutil.copy(dom, b / "p08-domain.hddl")
    (b / "README.md").write_text("not a problem")
    (b / "lost.hddl").write_text(prob.read_text())
    found = {(n, d.name if d else None, p.name) for n, d, p in problems(tmp_path)}
    assert found == {("A", "dfile01.hddl", "pfile01.hddl"), ("A", "dfile02.hddl", "pfile02.hddl"),
                     ("B", "p07-domain.pddl", "p07.pddl"), ("B", None, "lost.hddl")}
    rows = bench_ipc(tmp_path, 20, None, 2, 2.0, "B", lambda s: None)
    assert {r["problem"]: r["status"] for r in rows} == {"p07.pddl": "solved", "lost.hddl": "error"}


def test_an_hddl_domain_in_a_pddl_file_plans(rae, tmp_path):
    shutil.copy(DOMAINS / "hddl" / "tiny_domain.hddl", tmp_path / "domain.pddl")
    shutil.copy(DOMAINS / "hddl" / "tiny_problem.hddl", tmp_path / "p.pddl")
    code, out, err = rae("plan", tmp_path / "domain.pddl", tmp_path / "p.pddl", "--format", "ipc")
    assert code == 0, err
    assert out.splitlines()[0] == "==>"
