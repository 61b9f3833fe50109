"""The bridge to SWI-Prolog.

pyswip is safe from one thread only, so every Prolog call in a process goes
through one worker thread, which also initialises SWI-Prolog and cleans it
up at exit. Calls go to the predicates of `logic/api.pl`: each takes atoms, numbers
and strings (text in Prolog syntax, parsed with the domain operators) and
returns one JSON document as a string; errors are caught inside Prolog and
come back as `{"error": ...}`. A call is made through SWI-Prolog's foreign
interface directly (open a query on the predicate, read the answer as
text): pyswip's generic query() parses the goal and converts every binding,
which costs three times as much as the work of a small call.
"""
from __future__ import annotations

import atexit
import collections
import contextlib
import ctypes as _ctypes
import functools
import gc
import json
import threading
import types
from pathlib import Path
from typing import Any, Callable, Optional

from .errors import EngineError
from .results import gc_paused

LOGIC_DIR = Path(__file__).resolve().parent.parent / "logic"


class Atom(str):
    """An argument passed to Prolog as an atom (a module name, say)."""


ENGINE_C_STACK = 256 << 20


def prolog_string(text: str) -> str:
    """`text` as a Prolog string literal."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")
    return f'"{escaped}"'


class PrologBridge:
    """One SWI-Prolog engine, driven from its own worker thread."""

    _instance: "PrologBridge | None" = None
    _lock = threading.Lock()

    @classmethod
    def get(cls) -> "PrologBridge":
        """The process's bridge (SWI-Prolog can be initialised once per process)."""
        with cls._lock:
            if cls._instance is None:
                cls._instance = PrologBridge()
            return cls._instance

    def __init__(self) -> None:
        # the hand-off to the engine's thread: one caller at a time puts its
        # job in the slot and releases `_req`; the engine runs it, puts the
        # outcome there and releases `_rep`. Two plain locks: measured side
        # by side on a 1.5 ms foreign call, a Queue and an Event per call
        # added 0.09-0.14 ms to it, the locks 0.03-0.08 ms (alike, ~22 us,
        # for a call that does nothing).
        self._callers = threading.Lock()
        self._req = threading.Lock()
        self._req.acquire()
        self._rep = threading.Lock()
        self._rep.acquire()
        self._slot: Any = None
        self._pending = False          # a job still runs that no one waits for
        # the engine's C code recurses on deep terms (compiling a clause,
        # writing a term); a thread's default stack is too little for a
        # refinement tree tens of thousands of levels deep, and in this
        # thread SWI-Prolog cannot catch the overflow: the process crashed.
        # Reserved address space, not memory: only the pages used are.
        old = threading.stack_size(ENGINE_C_STACK)
        try:
            self._thread = threading.Thread(target=self._work, name="prolog", daemon=True)
            self._thread.start()
        finally:
            threading.stack_size(old)
        self._preds: dict = {}
        self._unread: collections.deque = collections.deque()  # tickets of trees never read
        self._prolog = self._run(self._start)
        atexit.register(self._cleanup)
        # what exists now (modules, classes, the engine's wrappers) lives as
        # long as the process: out of the collector's way, so that the
        # collections a large answer triggers do not walk it again (a
        # 50-block plan's tree: 3 ms -> 1 ms)
        gc.freeze()

    def _work(self) -> None:
        while True:
            self._req.acquire()
            fn = self._slot
            try:
                self._slot = (True, fn())
            except BaseException as exc:  # handed back to the caller
                self._slot = (False, exc)
            self._rep.release()

    def _run(self, fn: Callable[[], Any], timeout: Optional[float] = None) -> Any:
        if threading.current_thread() is self._thread:
            return fn()
        wait = -1 if timeout is None else timeout
        if not self._callers.acquire(timeout=wait):
            raise TimeoutError("the logic engine is busy")
        try:
            if self._pending:          # a job whose caller stopped waiting
                if not self._rep.acquire(timeout=wait):
                    raise TimeoutError("the logic engine is busy")
                self._pending = False
            self._slot = fn
            self._req.release()
            try:
                answered = self._rep.acquire(timeout=wait)
            except BaseException:      # interrupted (Ctrl-C): the job runs on
                self._pending = True
                raise
            if not answered:
                self._pending = True
                raise TimeoutError("the logic engine is busy")
            ok, value = self._slot
            self._slot = None
        finally:
            self._callers.release()
        if not ok:
            raise value
        return value

    @staticmethod
    def _start():
        from pyswip import Prolog

        prolog = Prolog()
        api = LOGIC_DIR / "api.pl"
        for goal in (
            "set_prolog_flag(debug_on_error, false)",
            "set_prolog_flag(verbose_load, silent)",
            # deep refinements (a recursive task per step of a long plan) need
            # deep stacks; a search that fills them ends as memory_limit
            "set_prolog_flag(stack_limit, 4_294_967_296)",
            # the local stack grows a megabyte at a time: it shares one block
            # with the global stack, and every growth copies both (after a
            # load, 8 MB of mostly free global stack). A deep search grew it
            # from 64 KB in four steps of 7 ms each (1000 blocks: 40 ms of
            # stack shifts in a 260-290 ms plan, now 10 ms; 12,500 page
            # faults, now 4,100)
            "set_prolog_stack(local, min_free(131072))",
            # the engine's own arithmetic compiled into its clauses (swipl
            # -O): 2.5% fewer instructions a search (Towers p12, SharpSAT).
            # Not a domain's: a domain's bad arithmetic stays an error of
            # the step that runs it
            "set_prolog_flag(optimise, true)",
            f"use_module({prolog_string(str(api))})",
            "set_prolog_flag(optimise, false)",
        ):
            list(prolog.query(goal))
        _register_asp_solver()
        return prolog

    def _cleanup(self) -> None:
        def stop():
            from pyswip import core

            core.PL_cleanup(0)

        # at interpreter exit the engine may already be gone, or still busy
        # (an interrupted search): then there is nothing to wait for
        with contextlib.suppress(Exception):
            self._run(stop, timeout=2.0)

    def run_in_engine(self, fn: Callable[[], Any]) -> Any:
        """Run `fn` on the engine's thread, so that the calls it makes need no
        hand-off between threads (a hand-off costs ~20-60 µs here, a small
        query ~12 µs). Rae runs its loop this way."""
        return self._run(fn)

    def forget_trees(self, ticket: int) -> None:
        """The engine may drop the trees of `ticket` (their answer is gone
        unread): done at the start of the next call, on the engine's thread
        (this runs wherever the garbage collector does)."""
        self._unread.append(ticket)

    def _drop_unread(self) -> None:
        tickets = []
        while self._unread:
            tickets.append(self._unread.popleft())
        if tickets:
            self._ffi_call("rae_forget_trees", (json.dumps(tickets),))

    def call(self, predicate: str, *args) -> dict:
        """Call `api:predicate(Args..., Out)` and return the decoded JSON
        answer. Arguments: Atom, int, float, or str (a Prolog string).
        Raises EngineError on `{"error": ...}`."""
        def job() -> str:
            if self._unread:
                self._drop_unread()
            return self._ffi_call(predicate, args)
        text = self._run(job)
        with gc_paused():
            answer = json.loads(text)
        if isinstance(answer, dict) and "error" in answer:
            raise EngineError(answer["error"], answer.get("kind", "error"))
        return answer

    def _ffi_call(self, predicate: str, args: tuple) -> str:
        from pyswip import core

        f = _ffi()
        pred = self._preds.get((predicate, len(args)))
        if pred is None:
            pred = core.PL_predicate(predicate.encode(), len(args) + 1, b"api")
            self._preds[(predicate, len(args))] = pred
        mark = _ctypes.c_size_t()
        f.mark_strings(_ctypes.byref(mark))   # PL_STRINGS_MARK: the text below is
        fid = core.PL_open_foreign_frame()      # released when the call ends
        try:
            t0 = core.PL_new_term_refs(len(args) + 1)
            for i, a in enumerate(args):
                t = t0 + i
                if isinstance(a, Atom):
                    f.put_atom(t, a.encode())
                elif isinstance(a, bool):
                    f.put_atom(t, b"true" if a else b"false")
                elif isinstance(a, int):
                    f.put_int64(t, a)
                elif isinstance(a, float):
                    f.put_float(t, a)
                else:
                    b = str(a).encode()
                    f.put_string(t, len(b), b)
            qid = core.PL_open_query(None, core.PL_Q_NODEBUG | core.PL_Q_CATCH_EXCEPTION, pred, t0)
            try:
                if not core.PL_next_solution(qid):
                    raise EngineError(f"the logic engine failed on {predicate}")
                out = _ctypes.c_char_p()
                size = _ctypes.c_size_t()
                if not f.get_nchars(t0 + len(args), _ctypes.byref(size), _ctypes.byref(out),
                                    _CVT_STRING | _REP_UTF8 | _BUF_STACK):
                    raise EngineError(f"{predicate} gave no text")
                return _ctypes.string_at(out, size.value).decode("utf-8")
            finally:
                core.PL_cut_query(qid)
        finally:
            core.PL_discard_foreign_frame(fid)
            f.release_strings(mark)


def _register_asp_solver() -> None:
    """Give the logic engine `user:rae_asp_solve(+Facts, +OptionsJSON, -AnswerJSON)`:
    clingo's multi-shot loop (asp.solve_facts) over a control graph the
    logic engine computed. SeRPE calls it for the classical fallback, from
    inside a search, on this same thread; a Python error comes back as an
    answer with status "error", never as an exception through C."""
    from pyswip import core

    f = _ffi()
    lib = core._lib

    def text(t: int) -> str:
        out = _ctypes.c_char_p()
        size = _ctypes.c_size_t()
        if not f.get_nchars(t, _ctypes.byref(size), _ctypes.byref(out),
                            _CVT_STRING | _REP_UTF8 | _BUF_STACK):
            raise ValueError("not a text")
        return _ctypes.string_at(out, size.value).decode("utf-8")

    def solve(t_facts: int, t_opts: int, t_out: int) -> int:
        try:
            from .asp import solve_facts

            answer = solve_facts(text(t_facts), json.loads(text(t_opts)))
        except Exception as e:  # noqa: BLE001 - reported to the caller, in Prolog
            answer = {"status": "error", "error": f"{type(e).__name__}: {e}"}
        b = json.dumps(answer).encode()
        return lib.PL_unify_chars(t_out, _PL_STRING | _REP_UTF8, len(b), b)

    cb = _FOREIGN3(solve)
    _KEEP.append(cb)                         # the C side holds only a pointer
    reg = lib.PL_register_foreign_in_module
    reg.argtypes = [_ctypes.c_char_p, _ctypes.c_char_p, _ctypes.c_int, _FOREIGN3, _ctypes.c_int]
    reg.restype = _ctypes.c_int
    lib.PL_unify_chars.argtypes = [_ctypes.c_size_t, _ctypes.c_int, _ctypes.c_size_t, _ctypes.c_char_p]
    lib.PL_unify_chars.restype = _ctypes.c_int
    reg(b"user", b"rae_asp_solve", 3, cb, 0)


_FOREIGN3 = _ctypes.CFUNCTYPE(_ctypes.c_int, _ctypes.c_size_t, _ctypes.c_size_t, _ctypes.c_size_t)
_KEEP: list = []
_PL_STRING = 6                     # SWI-Prolog.h, 9.x
_CVT_STRING = 0x0002
_REP_UTF8 = 0x00100000
_BUF_STACK = 0x00010000


@functools.lru_cache(maxsize=1)
def _ffi():
    """The few foreign-interface functions pyswip does not declare as we need them."""
    from pyswip import core

    lib = core._lib

    f = types.SimpleNamespace()
    f.put_atom = lib.PL_put_atom_chars
    f.put_atom.argtypes = [_ctypes.c_size_t, _ctypes.c_char_p]
    f.put_string = lib.PL_put_string_nchars
    f.put_string.argtypes = [_ctypes.c_size_t, _ctypes.c_size_t, _ctypes.c_char_p]
    f.put_int64 = lib.PL_put_int64
    f.put_int64.argtypes = [_ctypes.c_size_t, _ctypes.c_int64]
    f.put_float = lib.PL_put_float
    f.put_float.argtypes = [_ctypes.c_size_t, _ctypes.c_double]
    f.get_nchars = lib.PL_get_nchars
    f.get_nchars.argtypes = [_ctypes.c_size_t, _ctypes.POINTER(_ctypes.c_size_t),
                             _ctypes.POINTER(_ctypes.c_char_p), _ctypes.c_uint]
    f.get_nchars.restype = _ctypes.c_int
    # PL_STRINGS_MARK()/PL_STRINGS_RELEASE(): without them every text got with
    # BUF_STACK stays on SWI-Prolog's string stack ("Too many stacked strings")
    f.mark_strings = lib.PL_mark_string_buffers
    f.mark_strings.argtypes = [_ctypes.POINTER(_ctypes.c_size_t)]
    f.mark_strings.restype = None
    f.release_strings = lib.PL_release_string_buffers_from_mark
    f.release_strings.argtypes = [_ctypes.c_size_t]
    f.release_strings.restype = None
    for fn in (f.put_atom, f.put_string, f.put_int64, f.put_float):
        fn.restype = _ctypes.c_int
    return f
