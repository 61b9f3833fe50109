"""The bridge to SWI-Prolog.

pyswip is safe from one thread only, so every Prolog call in a process goes
through one worker thread, which also initialises SWI-Prolog and cleans it
up at exit. Calls are string queries to the predicates of `logic/api.pl`,
each returning one JSON document as a string; errors are caught inside
Prolog and come back as `{"error": ...}`.
"""
from __future__ import annotations

import atexit
import json
import queue
import threading
from pathlib import Path
from typing import Any, Callable

from .errors import EngineError

LOGIC_DIR = Path(__file__).resolve().parent.parent / "logic"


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
        self._jobs: queue.Queue = queue.Queue()
        self._thread = threading.Thread(target=self._work, name="prolog", daemon=True)
        self._thread.start()
        self._prolog = self._run(self._start)
        atexit.register(self._cleanup)

    def _work(self) -> None:
        while True:
            fn, box, done = self._jobs.get()
            try:
                box.append((True, fn()))
            except BaseException as exc:  # handed back to the caller
                box.append((False, exc))
            done.set()

    def _run(self, fn: Callable[[], Any]) -> Any:
        if threading.current_thread() is self._thread:
            return fn()
        box: list = []
        done = threading.Event()
        self._jobs.put((fn, box, done))
        done.wait()
        ok, value = box[0]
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
            f"use_module({prolog_string(str(api))})",
        ):
            list(prolog.query(goal))
        return prolog

    def _cleanup(self) -> None:
        def stop():
            from pyswip import core

            core.PL_cleanup(0)

        try:
            self._run(stop)
        except Exception:
            pass

    def call(self, predicate: str, *args: str) -> dict:
        """Call `api:predicate(Args..., Out)` with string arguments and
        return the decoded JSON answer. Raises EngineError on `{"error"}`."""
        goal = f"api:{predicate}({', '.join(args + ('Out',))})"

        def query():
            answers = list(self._prolog.query(goal, maxresult=1))
            if not answers:
                raise EngineError(f"the logic engine failed on {predicate}")
            out = answers[0]["Out"]
            return out.decode() if isinstance(out, bytes) else str(out)

        answer = json.loads(self._run(query))
        if isinstance(answer, dict) and "error" in answer:
            raise EngineError(answer["error"], answer.get("kind", "error"))
        return answer

    def call_void(self, goal: str) -> None:
        self._run(lambda: list(self._prolog.query(goal, maxresult=1)))
