"""One key for numba's on-disk cache of every compiled kernel.

numba decides whether a cached kernel is still good from its own source file's time stamp
and size alone. A kernel that calls a compiled helper from another module, or bakes in
another module's constant (the dynamics read the gust kinds from `ramair.wind`), keeps
running the old code after that other module is edited. So every module that holds
compiled code, or constants compiled into it, is listed in SOURCES; a hash of all their
texts is written beside each module's cache, and when it no longer matches, that module's
cached kernels are removed before any is loaded, and numba compiles them afresh.

A module with compiled code calls `keep_cache_current(globals())` after its last kernel;
a new such module is added to SOURCES (a test checks that none is missing).
"""

from __future__ import annotations

import hashlib
from functools import lru_cache
from pathlib import Path

#: Every module whose text can change what a compiled kernel does.
SOURCES = (
    "ramair.aero.section",
    "ramair.dynamics.eom",
    "ramair.dynamics.layout",
    "ramair.dynamics.stepping",
    "ramair.dynamics.two_body",
    "ramair.inflation.kernel",
    "ramair.mission.flight",
    "ramair.mission.guidance",
    "ramair.mission.reduced",
    "ramair.noise",
    "ramair.turbulence",
    "ramair.wind",
)
STAMP_SUFFIX = ".ramair-sources"


@lru_cache(maxsize=1)
def sources_hash() -> str:
    """sha256 over the texts of SOURCES, found beside this file (importing nothing: a
    lookup through the import system would import their packages, and with them other
    compiled modules, from inside a compiled module's import)."""
    package = Path(__file__).resolve().parent
    digest = hashlib.sha256()
    for name in SOURCES:
        path = package.joinpath(*name.split(".")[1:]).with_suffix(".py")
        digest.update(name.encode())
        digest.update(path.read_bytes())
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
    current = sources_hash()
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
