"""One key for numba's on-disk cache of every compiled kernel.

numba decides whether a cached kernel is still good from its own source file's time stamp
and size alone. A kernel that calls a compiled helper from another module, or bakes in
another module's constant (the dynamics read the gust kinds from `ramair.environment.wind`), keeps
running the old code after that other module is edited. So every module that holds
compiled code, or constants compiled into it, is listed in SOURCES; a hash of the texts of
the module and of the SOURCES it imports, directly or through others, is written beside
its cache, and when it no longer matches, that module's cached kernels are removed before
any is loaded, and numba compiles them afresh. A module that does not import another is
not recompiled when that one changes: the guidance laws are passed to the flight kernels
at run time (`ramair.mission.gnc.laws`), so an edit to one law recompiles that law alone.

A module with compiled code calls `keep_cache_current(globals())` after its last kernel;
a new such module is added to SOURCES (a test checks that none is missing).
"""

from __future__ import annotations

import hashlib
import re
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from functools import cache
from pathlib import Path

#: Every module whose text can change what a compiled kernel does.
SOURCES = (
    "ramair.aero.section",
    "ramair.dynamics.eom",
    "ramair.dynamics.kinds",
    "ramair.layout",
    "ramair.dynamics.stepping",
    "ramair.dynamics.two_body",
    "ramair.inflation.kernel",
    "ramair.mission.closed_loop",
    "ramair.mission.flight",
    "ramair.mission.gnc.control",
    "ramair.mission.gnc.estimator",
    "ramair.mission.gnc.glide",
    "ramair.mission.gnc.laws.course",
    "ramair.mission.gnc.laws.homing",
    "ramair.mission.gnc.laws.none",
    "ramair.mission.gnc.laws.phased",
    "ramair.mission.gnc.layout",
    "ramair.mission.gnc.navigation",
    "ramair.mission.gnc.start",
    "ramair.mission.reduced",
    "ramair.environment.noise",
    "ramair.environment.turbulence",
    "ramair.environment.wind",
)
STAMP_SUFFIX = ".ramair-sources"
_IMPORT = re.compile(
    r"^\s*(?:from\s+(ramair(?:\.\w+)*)\s+import|import\s+(ramair(?:\.\w+)*))", re.M
)


#: The parallel batch kernels. Into these alone are the per-drop bodies and what they call
#: inlined (numba's IR inlining, `into_batch_kernels`): numba's parfor passes over the
#: inlined body made it run twice as fast (the 6-DOF's 1,000 guided drops 6.9 s of kernel
#: against 14 s called), but inlining is most of the compile (120 s of `_run_guided`'s). A
#: kernel of a few drops (`ramair fly`, one trajectory) calls the same bodies instead and
#: compiles in seconds. The smallest helpers stay `inline="always"` everywhere: each called
#: one is compiled on its own, and once more for every integer constant it is called with
#: (numba specialises a call on its literal arguments: `_table(…, 3)`, `normal(seed, 2)`).
#: `_batch_derivative` is the 6-DOF's derivative as those kernels take it
#: (`ramair.dynamics.kinds`); `_batch_sense`, `_batch_advance` the dynamics models' parts of
#: a step (`ramair.mission.flight`) and `_reduced_rates` the glider's (`ramair.mission.reduced`),
#: brought into them by `@overload`s after numba's own inlining has run.
BATCH_KERNELS = frozenset(
    {
        "_run_guided",
        "_run_batch",
        "open_batch",
        "_batch_derivative",
        "_batch_sense",
        "_batch_advance",
        "_reduced_rates",
    }
)


def renamed(function, name: str):
    """`function` (a plain Python function) under the name `name`: a batch kernel's copy of
    a body the serial kernels take as it is (with `name` one of BATCH_KERNELS, numba's cost
    model inlines what the copy calls)."""
    import types

    copy = types.FunctionType(
        function.__code__, function.__globals__, name, function.__defaults__,
        function.__closure__,
    )  # fmt: skip
    copy.__qualname__ = name
    return copy


def into_batch_kernels(expr, caller, callee) -> bool:
    """numba's inline cost model (`@njit(inline=into_batch_kernels)`): inline the call into
    the function being compiled when that is one of BATCH_KERNELS, and call it otherwise.
    `caller` is the IR of the function being compiled, with everything already inlined into
    it, so a body inlined into a batch kernel has its own calls inlined too."""
    return caller.func_id.func_name in BATCH_KERNELS


def _path(name: str) -> Path:
    """The file of module `name`, found beside this one (importing nothing: a lookup
    through the import system would import their packages, and with them other compiled
    modules, from inside a compiled module's import)."""
    return Path(__file__).resolve().parent.joinpath(*name.split(".")[1:]).with_suffix(".py")


@cache
def depends_on(name: str) -> tuple[str, ...]:
    """The SOURCES whose texts can change module `name`'s kernels: itself, and the SOURCES
    it imports, directly or through other SOURCES."""
    found, todo = {name}, [name]
    while todo:
        text = _path(todo.pop()).read_text(encoding="utf-8")
        for match in _IMPORT.finditer(text):
            other = match.group(1) or match.group(2)
            if other in SOURCES and other not in found:
                found.add(other)
                todo.append(other)
    return tuple(sorted(found))


@cache
def sources_hash(name: str) -> str:
    """sha256 over the texts of `depends_on(name)`."""
    digest = hashlib.sha256()
    for other in depends_on(name):
        digest.update(other.encode())
        digest.update(_path(other).read_bytes())
    return digest.hexdigest()


def keep_cache_current(namespace: dict) -> None:
    """Remove the cached kernels of the module whose globals are `namespace` if any of
    SOURCES changed since they were written; then record the current hash."""
    from numba.core.registry import CPUDispatcher

    dispatchers = [
        v
        for v in namespace.values()
        if isinstance(v, CPUDispatcher) and getattr(v, "_cache", None) is not None
        and v.__module__ == namespace["__name__"]
    ]  # fmt: skip
    caches = {d._cache._cache_path for d in dispatchers if hasattr(d._cache, "_cache_path")}
    stem = Path(namespace["__file__"]).stem
    current = sources_hash(namespace["__name__"])
    for folder in map(Path, caches):
        stamp = folder / f"{stem}{STAMP_SUFFIX}"
        try:
            if stamp.read_text() == current:
                continue
        except OSError:
            pass  # no stamp yet: whatever is cached may predate this check
        for old in (*folder.glob(f"{stem}.*.nbi"), *folder.glob(f"{stem}.*.nbc")):
            old.unlink(missing_ok=True)
        try:
            folder.mkdir(parents=True, exist_ok=True)
            stamp.write_text(current)
        except OSError:  # a read-only install: numba then cannot cache there either
            pass


#: About how long a first run compiles on the README's machine (s): a flight's serial
#: kernels, and a batch's parallel ones (a Monte Carlo, `fly` of many drops); `ramair
#: warm-up` after installing does both ahead (benchmarks/bench_startup.py).
COMPILE_SECONDS = {"flight": 30, "batch": 130}


@contextmanager
def compile_notice(after: float = 2.0, stream=None, poll: float = 0.25) -> Iterator[None]:
    """While the body runs, say once on stderr when numba has been compiling for more than
    `after` s — a first run's kernels take a while, and a silent wait looks like a hang.

    Compiling is read off numba's global compiler lock, held while it compiles (and only
    briefly while it loads a cached kernel), by a watcher thread that never imports numba
    itself: a command that compiles nothing pays nothing."""
    stop = threading.Event()
    out = stream if stream is not None else sys.stderr

    def watch() -> None:
        held_since = None
        while not stop.wait(poll):
            module = sys.modules.get("numba.core.compiler_lock")
            lock = getattr(getattr(module, "global_compiler_lock", None), "_lock", None)
            if lock is None:
                continue
            free = lock.acquire(blocking=False)
            if free:
                lock.release()
                held_since = None
                continue
            now = time.monotonic()
            held_since = held_since if held_since is not None else now
            if now - held_since >= after:
                print(
                    "ramair: compiling the flight kernels once, about "
                    f"{COMPILE_SECONDS['flight']} s for a flight, "
                    f"{COMPILE_SECONDS['batch']} s for a batch's parallel kernels (cached "
                    "after; `ramair warm-up` does it ahead)",
                    file=out,
                    flush=True,
                )
                return

    watcher = threading.Thread(target=watch, name="ramair-compile-notice", daemon=True)
    watcher.start()
    try:
        yield
    finally:
        stop.set()
        watcher.join(timeout=1.0)
