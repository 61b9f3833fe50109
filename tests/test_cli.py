"""The `rae` command: output, JSON schema, exit codes, limits, help examples."""
import json
import re
import shlex

import pytest

from conftest import DOMAINS, ROOT

LOOPS = """\
type(robot, [r1]).
state_var(n(robot), integer, 0).
action(tick(R), [], [n(R) := n(R) + 1]).
method(m_spin(R), spin(R), [], [while(true, [tick(R)])]).
method(m_idle(R), idle(R), [], [while(true, [])]).
method(m_deep(R), deep(R), [], [tick(R), deep(R)]).
method(m_cycle(R), cycle(R), [], [cycle(R)]).
method(m_count(R), count(R), [], [while(n(R) < 5, [tick(R)])]).
"""


def test_plan_json_schema(rae):
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["status"] == "solved"
    assert d["plan"] == ["load(r1,c1,nil,p1,d1)", "move(r1,d1,d2)", "unload(r1,c1,c2,p2,d2)"]
    assert d["tree"]["method"] == "m2_put_in_pile(r1,c1,p1,d1,p2,d2)"
    assert d["tree"]["children"][1] == {"action": "load(r1,c1,nil,p1,d1)"}
    assert set(d["stats"]) >= {"nodes", "backtracks", "seconds", "depth"}
    assert d["valid"] is True
    # the flat form: preorder, children by id
    nodes = d["nodes"][0]
    assert [n["id"] for n in nodes] == list(range(len(nodes)))
    assert nodes[0]["method"] == d["tree"]["method"]
    assert [nodes[i] for i in nodes[0]["children"]][1] == {"id": nodes[0]["children"][1],
                                                           "action": "load(r1,c1,nil,p1,d1)"}


def test_a_deep_tree_is_given_flat(rae, tmp_path):
    """A refinement 2,000 levels deep: nested JSON that deep is more than
    Python's reader takes; the document must stay readable."""
    dom = tmp_path / "deep.pl"
    dom.write_text(LOOPS.replace("integer, 0)", "integer, 0).\n"
                                 "method(m_down(R), down(R), [n(R) >= 2000], []).\n"
                                 "method(m_down2(R), down(R), [n(R) < 2000], [tick(R), down(R)])"))
    code, out, err = rae("plan", dom, "--task", "down(r1)", "--json")
    assert code == 0, err
    d = json.loads(out)
    assert d["status"] == "solved" and len(d["plan"]) == 2000
    assert d["tree"] is None and d["trees"] is None
    nodes = d["nodes"][0]
    actions = [n["action"] for n in nodes if "action" in n]
    assert actions == d["plan"]
    # following the ids from the root reaches every node once
    seen, stack = [], [0]
    while stack:
        i = stack.pop()
        seen.append(i)
        stack.extend(reversed(nodes[i].get("children", [])))
    assert seen == list(range(len(nodes)))


def test_plan_readable(rae):
    code, out, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)")
    assert code == 0
    assert "status: solved" in out
    assert "1. load(r1,c1,nil,p1,d1)" in out
    assert "put_in_pile(c1,p2)  ⇐ m2_put_in_pile(r1,c1,p1,d1,p2,d2)" in out
    assert "├─ uncover(c1)  ⇐ m1_uncover(c1)" in out


def test_plan_without_the_validator(rae):
    code, out, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)", "--json",
                       "--no-validate")
    assert code == 0
    d = json.loads(out)
    assert d["status"] == "solved" and d["valid"] is None
    code, out, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)")
    assert "validator: plan and refinement tree valid" in out


def test_no_plan_exit_code(rae):
    code, out, _ = rae("plan", DOMAINS / "fetch.pl", DOMAINS / "fetch_sensor_broken.pl", "--json")
    assert code == 10
    assert json.loads(out)["status"] == "no_plan"


def test_dot_output(rae, tmp_path):
    dot = tmp_path / "tree.dot"
    code, _, _ = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)", "--dot", dot)
    assert code == 0
    text = dot.read_text()
    assert text.startswith("digraph refinement {")
    assert '"m2_put_in_pile(r1,c1,p1,d1,p2,d2)"' in text and "->" in text


@pytest.fixture
def loops(tmp_path):
    f = tmp_path / "loops.pl"
    f.write_text(LOOPS)
    return f


def test_endless_while_with_commands_hits_the_time_limit(rae, loops):
    code, out, _ = rae("plan", loops, "--task", "spin(r1)", "--time-limit", "1", "--json")
    assert code == 11
    assert json.loads(out)["status"] == "time_limit"


def test_endless_while_hits_the_node_limit(rae, loops):
    code, out, _ = rae("plan", loops, "--task", "spin(r1)", "--node-limit", "500", "--json")
    assert code == 12
    assert json.loads(out)["status"] == "node_limit"


def test_while_without_steps_does_not_hang(rae, loops):
    code, _, err = rae("plan", loops, "--task", "idle(r1)", timeout=60)
    assert code != 0 and "no step in 100000 iterations" in err


def test_endless_recursion_hits_the_depth_limit(rae, loops):
    code, out, _ = rae("plan", loops, "--task", "deep(r1)", "--depth-limit", "50", "--json")
    assert code == 13
    d = json.loads(out)
    assert d["status"] == "depth_limit" and d["stats"]["depth"] == 50


def test_recursion_back_into_the_same_state_is_a_cycle(rae, loops):
    """A task met again, in the same state, inside its own refinement is not
    refined again: the search space is finite and SeRPE says so."""
    code, out, _ = rae("plan", loops, "--task", "cycle(r1)", "--json")
    assert code == 10
    assert json.loads(out)["status"] == "no_plan"


def test_bounded_while_with_arithmetic(rae, loops):
    code, out, _ = rae("plan", loops, "--task", "count(r1)", "--json")
    assert code == 0
    assert json.loads(out)["plan"] == ["tick(r1)"] * 5


def test_iterative_deepening_reports_depth_limit(rae, loops):
    code, out, _ = rae("plan", loops, "--task", "deep(r1)", "--strategy", "id",
                       "--depth-limit", "20", "--json")
    assert code == 13


def test_instances_command(rae):
    code, out, _ = rae("instances", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)")
    assert code == 0
    assert out.strip() == "m2_put_in_pile(r1,c1,p1,d1,p2,d2)    C=c1, D=d1, D1=d2, P=p1, P1=p2, R=r1"
    code, out, _ = rae("instances", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)", "--json")
    assert json.loads(out)[0]["bindings"]["R"] == "r1"


def test_bad_strategy_is_a_usage_error(rae):
    code, _, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                       "--strategy", "bfs")
    assert code == 2 and "unknown strategy" in err


@pytest.mark.parametrize("option,value,message", [
    ("--time-limit", "0", "--time-limit must be a positive number of seconds, not 0.0"),
    ("--time-limit", "-5", "--time-limit must be a positive number of seconds"),
    ("--time-limit", "nan", "--time-limit must be a positive number of seconds, not nan"),
    ("--time-limit", "inf", "--time-limit must be a positive number of seconds, not inf"),
    ("--node-limit", "0", "--node-limit must be a whole number of at least 1, not 0"),
    ("--depth-limit", "-2", "--depth-limit must be a whole number of at least 1, not -2"),
    ("--horizon", "-1", "--horizon must be a whole number of at least 0, not -1"),
])
def test_a_limit_that_is_not_a_limit_is_refused_by_name(rae, option, value, message):
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                         option, value)
    assert code == 2 and message in err and "status" not in out, (code, out, err)


def test_a_task_with_text_after_it_is_refused(rae):
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2). halt")
    assert code == 20 and "more than one term" in err and "status" not in out, (code, out, err)
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2).")
    assert code == 0, err


def test_an_output_file_that_cannot_be_written_is_refused_before_the_work(rae, tmp_path):
    hddl = ROOT / "domains" / "hddl"
    missing = tmp_path / "no" / "such" / "folder"
    code, _, err = rae("import", hddl / "tiny_domain.hddl", hddl / "tiny_problem.hddl",
                       "-o", missing / "x.pl")
    assert code == 2 and f"cannot write the output file {missing / 'x.pl'}: no folder" in err, err
    code, _, err = rae("import", hddl / "tiny_domain.hddl", hddl / "tiny_problem.hddl", "-o", tmp_path)
    assert code == 2 and "is a folder, not a file" in err, err
    code, _, err = rae("bench", "ipc", hddl, "--out", missing / "r.csv")
    assert code == 2 and "cannot write the CSV file" in err, err
    code, out, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                         "--dot", missing / "t.dot")
    assert code == 2 and "cannot write the dot file" in err and "status" not in out, err
    assert "Traceback" not in err


def help_examples():
    from actor import cli
    for cmd in cli.app.registered_commands:
        doc = cmd.callback.__doc__ or ""
        for m in re.finditer(r"Example: (rae .+)", doc):
            yield m.group(1)


@pytest.mark.parametrize("example", list(help_examples()))
def test_help_examples_run(rae, example):
    argv = shlex.split(example)[1:]
    code, out, err = rae(*argv)
    assert code == 0, err
    assert "Traceback" not in err


def test_generate_is_seeded(rae):
    a = rae("generate", "blocks", "15", "--seed", "3")[1]
    b = rae("generate", "blocks", "15", "--seed", "3")[1]
    c = rae("generate", "blocks", "15", "--seed", "4")[1]
    assert a == b and a != c


def test_interrupt_stops_a_search_at_once(loops):
    import signal
    import subprocess
    import sys
    import time
    p = subprocess.Popen([sys.executable, "-m", "actor", "plan", str(loops), "--task", "spin(r1)",
                          "--time-limit", "100"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         text=True, cwd=ROOT)
    time.sleep(2)
    p.send_signal(signal.SIGINT)
    out, err = p.communicate(timeout=20)
    assert p.returncode == 130 and "interrupted" in err and "Traceback" not in err


def _children(pid: int) -> list[int]:
    """The processes whose parent is `pid` (from /proc)."""
    import os
    kids = []
    for d in os.listdir("/proc"):
        if d.isdigit():
            try:
                with open(f"/proc/{d}/stat") as f:
                    if int(f.read().rsplit(")", 1)[1].split()[1]) == pid:
                        kids.append(int(d))
            except (OSError, IndexError, ValueError):
                pass
    return kids


@pytest.mark.parametrize("how", ["SIGINT", "SIGTERM", "SIGKILL"])
@pytest.mark.parametrize("backend", ["asp", "portfolio"])
def test_the_solver_processes_end_with_the_command_however_it_ends(tmp_path, backend, how):
    """clingo runs in a process of its own (and the portfolio's engines in
    theirs): they end with the command, also when it is killed by a signal
    it cannot handle, not solving on as orphans."""
    import os
    import signal
    import subprocess
    import sys
    import time

    from actor.generate import containers_problem
    f = tmp_path / "c4.pl"
    f.write_text(containers_problem(4, 7))          # --optimal runs to its time limit
    p = subprocess.Popen([sys.executable, "-m", "actor", "plan", str(f), "--backend", backend,
                          "--optimal", "--time-limit", "100"], stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True, cwd=ROOT)
    deadline = time.time() + 20
    while not _children(p.pid) and time.time() < deadline:
        time.sleep(0.1)
    kids = _children(p.pid)
    if not kids:                                    # say why, for a run that fails here
        p.kill()
        out, err = p.communicate(timeout=20)
        pytest.fail(f"no solver process started (exit {p.returncode}): {out[-500:]} {err[-500:]}")
    time.sleep(1)
    p.send_signal(getattr(signal, how))
    p.communicate(timeout=20)
    deadline = time.time() + 10
    alive = kids
    while alive and time.time() < deadline:
        time.sleep(0.1)
        alive = [k for k in kids if os.path.exists(f"/proc/{k}") and
                 open(f"/proc/{k}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
    assert not alive, f"left running after {how}: {alive}"
