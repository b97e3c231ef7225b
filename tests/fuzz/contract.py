"""The contract every `ramair` run must keep, whatever its input, and ways to run it.

1. The exit status is 0 (success), 1 (an analysis that failed: no trim, divergence) or
   2 (bad input). 3 (internal error) and any uncaught exception are bugs.
2. No "Traceback" on stdout or stderr.
3. On 1 or 2 the last line of stderr starts with "ramair: error:" (warnings may come before
   it); for 2, Click's own usage box ("Usage:") is accepted too.
4. On success stdout has no non-finite number (nan, inf, Infinity); with --json it is strict
   JSON whose every number is finite.
5. After a failure no new file is left in the folder the outputs were to go to.

Runs are in-process through tests.conftest.run_cli (typer's CliRunner on ramair.cli.app),
each under a wall-clock limit. `run_isolated` runs one in a fresh interpreter with a memory
and time limit, for inputs that could make the current code allocate or loop without end.
"""

from __future__ import annotations

import json
import math
import os
import re
import shlex
import signal
import subprocess
import sys
import tempfile
import time
import traceback
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
EXAMPLES = REPO / "examples"
PROFILE = os.environ.get("RAMAIR_FUZZ_PROFILE", "ci")

#: A call slower than this fails (inputs too large must be refused, not run), s.
CALL_LIMIT_S = float(os.environ.get("RAMAIR_FUZZ_CALL_LIMIT_S", "20"))
#: Memory a run in `run_isolated` may take (bytes of address space).
ISOLATED_MEMORY = 6 * 2**30

#: A non-finite number as Python, JSON or C print it; not "inflation", "info", "infinite".
NONFINITE = re.compile(r"\b(?:nan|inf|infinity)\b", re.IGNORECASE)
ERROR_PREFIX = "ramair: error:"


def examples(ci: int, large: int = 500) -> int:
    """max_examples for a test: `ci` under the default profile, `large` under 'large'."""
    return ci if PROFILE == "ci" else large


@dataclass
class Outcome:
    """What one run gave: status, the two streams, and an uncaught exception if any."""

    args: list[str]
    exit_code: int | None
    stdout: str
    stderr: str
    exception: str | None = None  # repr of an exception that was not a SystemExit
    traceback: str = ""
    seconds: float = 0.0
    timed_out: bool = False

    def describe(self) -> str:
        lines = [
            f"command: ramair {shlex.join(self.args)}",
            f"exit code: {self.exit_code}  ({self.seconds:.2f} s)",
        ]
        if self.timed_out:
            lines.append(f"TIMED OUT after {self.seconds:.1f} s")
        if self.exception:
            lines.append(f"uncaught exception: {self.exception}")
            lines.append(self.traceback.rstrip())
        lines.append("stderr (end): " + repr(self.stderr[-1500:]))
        lines.append("stdout (start): " + repr(self.stdout[:1500]))
        return "\n".join(lines)


class CallTimedOut(Exception):
    """A run took longer than CALL_LIMIT_S."""


def _on_alarm(signum, frame):
    raise CallTimedOut(f"ramair took longer than {CALL_LIMIT_S:g} s")


def invoke(args: Sequence[object], limit: float = CALL_LIMIT_S) -> Outcome:
    """Run `ramair ARGS` in-process (tests.conftest.run_cli) with a wall-clock limit."""
    from tests.conftest import run_cli

    args = [str(a) for a in args]
    old = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, limit)
    start = time.perf_counter()
    try:
        result = run_cli(*args)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
    seconds = time.perf_counter() - start
    exc = result.exception
    outcome = Outcome(args, result.exit_code, result.stdout, result.stderr, seconds=seconds)
    if exc is not None and not isinstance(exc, SystemExit):
        outcome.exception = repr(exc)
        outcome.traceback = "".join(traceback.format_exception(*result.exc_info))
        outcome.timed_out = isinstance(exc, CallTimedOut)
    # a last-resort handler in the CLI may have caught CallTimedOut itself
    outcome.timed_out = outcome.timed_out or seconds >= limit
    return outcome


_CHILD = r"""
import json, resource, sys, time, traceback
sys.path.insert(0, sys.argv[1])
limit = int(sys.argv[2])
resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
from tests.conftest import run_cli
start = time.perf_counter()
result = run_cli(*sys.argv[4:])
seconds = time.perf_counter() - start
exc = result.exception
record = {"exit_code": result.exit_code, "stdout": result.stdout, "stderr": result.stderr,
          "exception": None, "traceback": "", "seconds": seconds}
if exc is not None and not isinstance(exc, SystemExit):
    record["exception"] = repr(exc)
    record["traceback"] = "".join(traceback.format_exception(*result.exc_info))
with open(sys.argv[3], "w") as fh:
    json.dump(record, fh)
"""


def run_isolated(args: Sequence[object], limit: float = CALL_LIMIT_S) -> Outcome:
    """Run `ramair ARGS` through run_cli in a fresh interpreter, killed after `limit`
    seconds of work (interpreter start-up not counted) and limited to ISOLATED_MEMORY."""
    args = [str(a) for a in args]
    startup = 15.0  # importing numpy, scipy, numba and ramair, loading numba's cache
    with tempfile.TemporaryDirectory() as tmp:
        record_path = Path(tmp) / "record.json"
        start = time.perf_counter()
        try:
            subprocess.run(
                [sys.executable, "-c", _CHILD, str(REPO), str(ISOLATED_MEMORY), record_path, *args],
                cwd=REPO,
                timeout=limit + startup,
                capture_output=True,
                check=False,
            )
        except subprocess.TimeoutExpired:
            seconds = time.perf_counter() - start
            return Outcome(args, None, "", "", "timeout", seconds=seconds, timed_out=True)
        seconds = time.perf_counter() - start
        if not record_path.exists():  # killed by the memory limit, or crashed
            return Outcome(
                args, None, "", "", "the interpreter died (out of memory?)", seconds=seconds
            )
        record = json.loads(record_path.read_text())
    outcome = Outcome(args, **record)
    outcome.timed_out = outcome.seconds >= limit
    return outcome


def files_in(folder: Path) -> set[str]:
    """Every file under `folder`, as paths relative to it."""
    return {str(p.relative_to(folder)) for p in Path(folder).rglob("*") if not p.is_dir()}


def _strict_constant(name: str):
    raise ValueError(f"non-finite number {name} in the JSON output")


def _non_finite_numbers(value, where: str = "$") -> list[str]:
    if isinstance(value, bool):
        return []
    if isinstance(value, float):
        return [] if math.isfinite(value) else [f"{where} = {value!r}"]
    if isinstance(value, dict):
        return [x for k, v in value.items() for x in _non_finite_numbers(v, f"{where}.{k}")]
    if isinstance(value, list):
        return [x for i, v in enumerate(value) for x in _non_finite_numbers(v, f"{where}[{i}]")]
    return []


def assert_contract(
    outcome: Outcome,
    before: set[str],
    after: set[str],
    json_expected: bool | None = None,
) -> None:
    """Fail with a description of the run unless it kept the contract (module docstring)."""
    if json_expected is None:
        json_expected = "--json" in outcome.args
    problems: list[str] = []
    if outcome.timed_out:
        problems.append("the run did not finish in time (inputs that large must be refused)")
    if outcome.exception is not None:
        problems.append(f"an exception escaped: {outcome.exception}")
    if outcome.exit_code not in (0, 1, 2):
        problems.append(f"exit code {outcome.exit_code} is not 0, 1 or 2")
    for name, text in (("stdout", outcome.stdout), ("stderr", outcome.stderr)):
        if "Traceback" in text:
            problems.append(f"'Traceback' on {name}")
    if outcome.exit_code in (1, 2):
        lines = outcome.stderr.strip().splitlines()
        last = lines[-1] if lines else ""
        usage = outcome.exit_code == 2 and "Usage:" in outcome.stderr + outcome.stdout
        if not (last.startswith(ERROR_PREFIX) or usage):
            problems.append(f"the last line of stderr does not start with {ERROR_PREFIX!r}")
    if outcome.exit_code == 0 and outcome.exception is None:
        found = NONFINITE.search(outcome.stdout)
        if found:
            context = outcome.stdout[max(0, found.start() - 60) : found.end() + 20]
            problems.append(f"non-finite number in the output: ...{context!r}...")
        if json_expected:
            try:
                data = json.loads(outcome.stdout, parse_constant=_strict_constant)
            except ValueError as exc:
                problems.append(f"--json output is not strict JSON: {exc}")
            else:
                bad = _non_finite_numbers(data)
                if bad:
                    problems.append(f"non-finite numbers in the JSON: {bad[:5]}")
    if outcome.exit_code != 0:
        new = sorted(after - before)
        if new:
            problems.append(f"files left after a failure: {new}")
    assert not problems, "; ".join(problems) + "\n" + outcome.describe()


#: When set, every run appends its exit code, time, command and error line to this file:
#: a way to see how deep the generated inputs get (how many pass validation).
LOG = os.environ.get("RAMAIR_FUZZ_LOG")


def _log(outcome: Outcome) -> None:
    lines = outcome.stderr.strip().splitlines()
    last = (outcome.exception or (lines[-1] if lines else ""))[:160]
    with open(LOG, "a", encoding="utf-8") as fh:
        command = " ".join(outcome.args[:1] + outcome.args[2:])[:120]
        fh.write(f"{outcome.exit_code}\t{outcome.seconds:.2f}\t{command}\t{last!r}\n")


def check(
    args: Sequence[object],
    folder: Path,
    json_expected: bool | None = None,
    isolated: bool = False,
) -> Outcome:
    """Run `ramair ARGS`, its outputs going to `folder`, and assert the contract."""
    before = files_in(folder)
    outcome = run_isolated(args) if isolated else invoke(args)
    after = files_in(folder)
    if LOG:
        _log(outcome)
    assert_contract(outcome, before, after, json_expected)
    return outcome


__all__ = [
    "CALL_LIMIT_S",
    "EXAMPLES",
    "NONFINITE",
    "Outcome",
    "assert_contract",
    "check",
    "examples",
    "files_in",
    "invoke",
    "run_isolated",
]
