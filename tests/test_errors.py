"""Bad input: one `file:line:col: error: message` line per problem, a
non-zero exit, never a traceback."""
import re
import textwrap

import pytest
from conftest import DOMAINS

BASE = """\
type(robot, [r1]).
type(location, [l1, l2]).
state_var(loc(robot), location).
state_var(busy(robot), boolean, f).
action(move(R, L), [loc(R) \\= L], [loc(R) := L]).
method(m_go(R, L), go(R, L), [], [move(R, L)]).
init(loc(r1), l1).
"""

# (id, text appended to BASE, expected line, expected message fragment)
CASES = [
    ("syntax", "method(m_x(R), x(R), [], [move(R, l1)).\n", 8, "syntax error"),
    ("unknown-call", "method(m_y(R), y(R), [], [fly(R)]).\n", 8,
     "unknown task or command fly/1"),
    ("arity", "method(m_y(R), y(R), [], [move(R)]).\n", 8,
     "arity mismatch: move/1 is used but move/2 is declared"),
    ("task-no-method", "method(m_y(R), y(R), [], [go2(R, l1)]).\n", 8,
     "unknown task or command go2/2"),
    ("effect-undeclared", "action(jump(R), [], [height(R) := 3]).\n", 8,
     "undeclared state variable height(_"),
    ("init-range", "init(busy(r1), maybe).\n", 8, "value maybe of busy(r1) is outside its range"),
    ("world-choice-list", "world_choice(loc(r1), l1).\n", 8,
     "world_choice/2 takes a non-empty list of values"),
    ("world-choice-range", "world_choice(loc(r1), [l1, l9]).\n", 8,
     "world_choice/2: value l9 of loc(r1) is outside its range"),
    ("world-choice-sv", "world_choice(height(r1), [l1]).\n", 8,
     "world_choice/2: height(r1) is not a declared state variable"),
    ("failure-effect", "failure_effect(move(_, _), [busy]).\n", 8, "not an effect: busy"),
    ("failure-effect-cmd", "failure_effect(fly(_), []).\n", 8,
     "failure_effect/2: fly(_"),
    ("outcome-test", "outcome(move(_, _), shiny(r1), []).\n", 8, "unknown relation shiny/1"),
    ("failure-probability", "failure_probability(move(_, _), 2).\n", 8,
     "a probability between 0 and 1, not 2"),
    ("init-type", "init(loc(l1), l2).\n", 8, "l1 is not an object of type robot"),
    ("init-twice", "init(busy(r1), t).\ninit(loc(r1), l2).\n", 9,
     "loc(r1) is given a value twice by init/2"),
    ("init-undeclared", "init(color(r1), red).\n", 8, "undeclared state variable color(r1)"),
    ("unbound-effect", "action(teleport(R), [], [loc(R) := L]).\n", 8,
     "unbound variable L in the effects of teleport"),
    ("duplicate-method", "method(m_go(R, L), go(R, L), [busy(R)], [move(R, L)]).\n", 8,
     "duplicate method name m_go/2"),
    ("test-unknown", "method(m_z(R), z(R), [flying(R)], []).\n", 8,
     "unknown relation flying/1 in a test"),
    ("sv-arity", "method(m_z(R), z(R), [loc(R, l1) = l2], []).\n", 8,
     "arity mismatch: state variable loc has arity 1, used with 2 arguments"),
    ("unknown-type", "state_var(color(robot), colour).\n", 8, "not a range: colour"),
    ("bad-keyword", "method(m_q, q, []).\n", 8, "method/3: a method declaration takes 4 arguments"),
    ("directive", ":- initialization(main).\n", 8, "directives are not allowed"),
    ("unbound-param", "method(m_w(R, X), w(R), [], [move(R, l1)]).\n", 8,
     "parameter X is bound neither by the task nor by the precondition"),
    ("assign-undeclared", "method(m_v(R), v(R), [], [speed(R) := 2]).\n", 8,
     "undeclared state variable speed(_"),
    ("problem-task", "task(go(r1)).\n", 8, "arity mismatch: go/1 is used but go/2 is declared"),
    ("bad-time", "task(go(r1, l2), soon).\n", 8, "an arrival time must be a number"),
    ("sv-used-as-statement", "method(m_u(R), u(R), [], [busy(R)]).\n", 8,
     "busy(_"),
    ("include-nul", "include('other\\0.pl').\n", 8, "a file name cannot hold a NUL character"),
]


@pytest.mark.parametrize("name,extra,line,fragment", CASES, ids=[c[0] for c in CASES])
def test_bad_domain(rae, tmp_path, name, extra, line, fragment):
    f = tmp_path / f"{name}.pl"
    f.write_text(BASE + extra)
    code, out, err = rae("check", f)
    assert code == 20, (out, err)
    assert "Traceback" not in err
    lines = [l for l in err.splitlines() if ": error: " in l]
    assert lines, err
    assert any(l.startswith(f"{f}:{line}:") and fragment in l for l in lines), err
    for l in lines:
        assert re.match(rf"^{re.escape(str(f))}:\d+:\d+: error: .+", l), l


def test_an_object_of_two_unrelated_types_is_a_warning(rae, tmp_path):
    f = tmp_path / "two.pl"
    f.write_text(BASE + "type(location, [r1]).\n")
    code, out, err = rae("check", f)
    assert code == 0, err
    assert f"{f}:8:" in err and "warning: object r1 is declared with types robot and location" in err


def test_good_base_is_clean(rae, tmp_path):
    f = tmp_path / "ok.pl"
    f.write_text(BASE)
    code, out, err = rae("check", f)
    assert code == 0, err
    assert "ok:" in out


def test_column_points_at_the_culprit(rae, tmp_path):
    f = tmp_path / "col.pl"
    f.write_text(BASE + "method(m_y(R), y(R), [],\n       [move(R, l1), fly(R)]).\n")
    code, _, err = rae("check", f)
    assert code == 20
    assert f"{f}:9:22: error: unknown task or command fly/1" in err


def test_several_errors_each_on_its_own_line(rae, tmp_path):
    f = tmp_path / "many.pl"
    f.write_text(BASE + "init(busy(r1), maybe).\nmethod(m_y(R), y(R), [], [fly(R)]).\n"
                 "oops(.\n")
    code, _, err = rae("check", f)
    assert code == 20
    errors = [l for l in err.splitlines() if ": error: " in l]
    assert len(errors) == 3, err
    assert [int(l.split(":")[1]) for l in errors] == [8, 9, 10]


def test_missing_file(rae, tmp_path):
    code, _, err = rae("check", tmp_path / "nope.pl")
    assert code == 20 and "no such file" in err and "Traceback" not in err


def test_problem_file_errors_name_the_problem_file(rae, tmp_path):
    d = tmp_path / "d.pl"
    d.write_text(BASE)
    p = tmp_path / "p.pl"
    p.write_text("init(busy(r1), t).\ninit(loc(r1), mars).\n")
    code, _, err = rae("plan", d, p, "--task", "go(r1,l2)")
    assert code == 20
    assert f"{p}:2:" in err and "mars" in err


@pytest.mark.parametrize("task,fragment", [
    ("go(r1", "bad task"),
    ("fly(r1)", "unknown task fly/1"),
    ("go(X, l1)", "must be ground"),
])
def test_bad_task(rae, tmp_path, task, fragment):
    d = tmp_path / "d.pl"
    d.write_text(BASE)
    code, _, err = rae("plan", d, "--task", task)
    assert code == 20, err
    assert fragment in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1, err        # one line, saying where


def test_a_task_that_does_not_read_says_where(rae, tmp_path):
    d = tmp_path / "d.pl"
    d.write_text(BASE)
    code, _, err = rae("plan", d, "--task", "go(r1")
    assert code == 20 and "syntax error: operator expected near character" in err


def test_a_negative_memory_limit_is_a_usage_error(rae):
    code, _, err = rae("plan", DOMAINS / "containers.pl", "--task", "put_in_pile(c1,p2)",
                       "--backend", "asp", "--memory-limit", "-5")
    assert code == 2 and "--memory-limit must be" in err and "Traceback" not in err


def test_no_task_anywhere(rae, tmp_path):
    d = tmp_path / "d.pl"
    d.write_text(BASE)
    code, _, err = rae("plan", d)
    assert code == 20 and "no task given" in err


def test_warning_does_not_fail(rae, tmp_path):
    d = tmp_path / "d.pl"
    d.write_text(BASE + "event(meteor(l1), 2).\n")
    code, _, err = rae("check", d)
    assert code == 0
    assert ": warning: no method refines event meteor/1" in err


@pytest.mark.parametrize("content,fragment", [
    (bytes(range(128, 256)) * 3, "not UTF-8 text"),
    (b"type(robot, [r1]).\n\xff\xfe(\n", "not UTF-8 text"),
])
def test_binary_input(rae, tmp_path, content, fragment):
    for name in ("bin.pl", "bin.hddl"):
        f = tmp_path / name
        f.write_bytes(content)
        args = ("check", f) if name.endswith(".pl") else ("plan", f, f)
        code, _, err = rae(*args)
        assert code == 20 and fragment in err and "Traceback" not in err, err


def test_directory_instead_of_a_file(rae, tmp_path):
    code, _, err = rae("check", tmp_path)
    assert code == 20 and "it is a directory" in err


def test_deep_terms_in_the_engine_do_not_bring_the_process_down(tmp_path):
    # the engine's thread has room for the C recursion a term 300,000 levels
    # deep needs (compiling it into a clause): with a thread's default stack
    # the process died of a segmentation fault
    f = tmp_path / "deep.pl"
    f.write_text("""
state_var(n, integer, 0).
action(inc, [], [n := n + 1]).
mk(0, leaf) :- !.
mk(N, node(x, i, [action(a), T])) :- N1 is N-1, mk(N1, T).
deep :- mk(300000, T), assertz(st(T)).
method(m1, go, [deep], [inc]).
task(go).
""")
    import subprocess
    import sys
    code = f"from actor import load_domain; print(load_domain({str(f)!r}).plan(validate=False).status.value)"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-500:]
    assert p.stdout.strip() == "solved"
