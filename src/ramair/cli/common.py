"""What every command shares: the error contract, output-path checks, common options, and
tables built from a result's declared quantities. No physics here."""

from __future__ import annotations

import csv
import functools
import json
import math
import os
import sys
import warnings
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.console import Console
from rich.table import Table
from rich.text import Text

from ramair.errors import AnalysisError, InputError, RamairError
from ramair.files import atomic_path, check_output_file
from ramair.quantities import Quantity

# Piped output gets a fixed, generous width so wide tables do not wrap their numbers. User
# text (system names, file names, values) is printed as it is: no markup, no emoji codes.
out = Console(
    highlight=False, markup=False, emoji=False, width=None if sys.stdout.isatty() else 120
)
err = Console(stderr=True, highlight=False, markup=False, emoji=False, soft_wrap=True)

#: Exit status of a run whose input was refused, and of an analysis without an answer.
BAD_INPUT, FAILED = 2, 1
#: Exit status of an internal error (a bug in ramair), reported in one line like the others.
INTERNAL = 3
#: Formats `--plot` writes, by suffix.
PLOT_SUFFIXES = (".png", ".pdf", ".svg")


# --- the error contract --------------------------------------------------------------------
@contextmanager
def reported(options: Mapping[str, str] | None = None) -> Iterator[None]:
    """Turn ramair's errors into one line on stderr and an exit status.

    Bad input (`InputError`) exits 2; an analysis without an answer (`AnalysisError`: no
    trim, a lift coefficient the model cannot reach, divergence) exits 1. An
    error raised by the library names its own field (``CL``, ``altitude``); `options` maps
    those to the command-line option the user typed (``--cl``). Anything else is a bug in
    ramair: one line saying so, exit 3 (RAMAIR_DEBUG=1 shows the traceback). Python
    warnings from the libraries underneath print as one line each, and floating-point
    warnings not at all (every printed result is checked to be finite).
    """
    from ramair.compiled import compile_notice

    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message=r".*encountered in", category=RuntimeWarning)
        warnings.showwarning = _one_line_warning
        with _contract(options), compile_notice():
            yield


def _one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    warn([f"{category.__name__}: {message}"])


@contextmanager
def _contract(options: Mapping[str, str] | None) -> Iterator[None]:
    try:
        yield
    except InputError as exc:
        field = (options or {}).get(exc.field, exc.field)
        shown = exc if field == exc.field else InputError(field, exc.value, exc.allowed)
        fail(f"{shown}", BAD_INPUT)
    except RamairError as exc:  # AnalysisError and its kind: no answer
        fail(f"{exc}", FAILED)
    except MemoryError:
        fail("out of memory: ask for fewer points, steps or trajectories", FAILED)
    except BrokenPipeError:
        # the reader of stdout stopped reading (`ramair … | head`): not ramair's error; stop
        # quietly, with stdout pointed at /dev/null so that the exit's flush cannot fail too
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        raise typer.Exit(FAILED) from None
    except Exception as exc:
        # Typer's own exits and usage errors pass through: it reports them itself.
        if type(exc).__module__.split(".")[0] in ("typer", "click") or os.environ.get(
            "RAMAIR_DEBUG"
        ):
            raise
        where = exc.__traceback__
        while where is not None and where.tb_next is not None:
            where = where.tb_next
        at = (
            f" at {Path(where.tb_frame.f_code.co_filename).name}:{where.tb_lineno}" if where else ""
        )
        fail(
            f"internal error{at}: {type(exc).__name__}: {exc} (a bug in ramair; "
            "RAMAIR_DEBUG=1 shows the traceback)",
            INTERNAL,
        )


def fail(message: str, status: int) -> None:
    """Print `ramair: error: MESSAGE` on one line and exit with `status`."""
    err.print(Text(f"ramair: error: {' '.join(str(message).split())}"))
    raise typer.Exit(status)


def warn(warnings: Iterable[str]) -> None:
    """Each warning on a line of its own on stderr."""
    for w in warnings:
        err.print(Text(f"ramair: warning: {w}"))


def command(app: typer.Typer, name: str, options: Mapping[str, str] | None = None) -> Callable:
    """Register `fn` as command `name` of `app`, its whole body under the error contract."""

    def register(fn: Callable) -> Callable:
        @functools.wraps(fn)
        def run(*args: Any, **kwargs: Any) -> Any:
            with reported(options):
                return fn(*args, **kwargs)

        return app.command(name)(run)

    return register


# --- options every family uses -------------------------------------------------------------
SystemFile = Annotated[
    Path,
    typer.Argument(help="System file (TOML), e.g. examples/standard-300m2.toml", metavar="FILE"),
]
JsonFlag = Annotated[
    bool, typer.Option("--json", help="Print the result as JSON instead of a table.")
]
CsvPath = Annotated[
    Path | None,
    typer.Option("--csv", help="Also write the table to this CSV file.", metavar="PATH"),
]
Altitude = Annotated[float, typer.Option(help="Altitude, m (ISA, -1000 to 30000).")]
#: Altitudes a canopy flies at, m: from below-sea-level drop zones to above §1's 35,000 ft.
FLIGHT_ALTITUDES = (-1000.0, 30_000.0)


#: `--examples`: ramair's examples folder, for the commands that run on the shipped files.
ExamplesOption = Annotated[
    Path | None,
    typer.Option(
        "--examples",
        help="The examples folder of ramair's repository [default: found beside it].",
        show_default=False,
    ),
]


def examples_folder(given: Path | None, default: Path) -> Path:
    """The examples folder asked (`--examples`), or `default`; one that is not a folder is
    refused naming the option."""
    folder = Path(given or default)
    if not folder.is_dir():
        raise InputError("--examples", str(folder), "is not a folder (give ramair's examples/)")
    return folder


def plot_option(what: str) -> Any:
    """A `--plot PATH` option writing `what`."""
    return typer.Option(help=f"Write {what} to this PNG (or .pdf, .svg).", metavar="PATH")


def check_plot(path: Path | None, option: str = "--plot") -> None:
    """Refuse a figure path before any work: folder, writability and a known format."""
    if path is None:
        return
    check_output_file(path, option)
    if path.suffix.lower() not in PLOT_SUFFIXES:
        raise InputError(option, str(path), f"must end in {', '.join(PLOT_SUFFIXES)}")


def check_outputs(inputs: tuple[Path | None, ...] = (), **paths: Path | None) -> None:
    """Check output files given as option=path (``csv=...``) before any work is done; none
    may be one of the run's `inputs`, nor two of them the same file."""
    given = tuple(p for p in inputs if p is not None)
    seen: list[Path] = []
    for option, path in paths.items():
        if path is None:
            continue
        name = "-" * (1 + (len(option) > 1)) + option.replace("_", "-")
        check_output_file(path, name, given)
        if option == "plot":
            check_plot(path, name)
        if any(Path(path).absolute() == other for other in seen):
            raise InputError(name, str(path), "is already another output of this run")
        seen.append(Path(path).absolute())


def load(path: Path):
    """Read a system file — and the canopy table it names, so that a broken table is refused
    by every command — and print its warnings (values merely unusual) on stderr."""
    from ramair.system import load_system

    system = load_system(path)
    if system.canopy.table:
        from ramair.aero.table import CanopyTable

        CanopyTable.read_csv(system.canopy.table)
    warn(system.warnings())
    return system


def inputs_of(file: Path | None, system=None) -> tuple[Path, ...]:
    """The files a run reads: the system file and the canopy table and section it names."""
    found = [file] if file is not None else []
    if system is not None:
        if system.canopy.table:
            found.append(Path(system.canopy.table))
        section = system.canopy.section
        if section is not None and section.airfoil.lower().endswith(".dat"):
            found.append(Path(section.airfoil))
    return tuple(found)


# --- numbers and values --------------------------------------------------------------------
def finite(data: Any, where: str = "result") -> Any:
    """`data` unchanged, or an AnalysisError if any number in it is NaN or infinite."""
    if isinstance(data, float) and not math.isfinite(data):
        raise AnalysisError(f"the analysis gave a non-finite {where} ({data}); no result")
    if isinstance(data, Mapping):
        for k, v in data.items():
            finite(v, str(k))
    elif isinstance(data, list | tuple):
        for v in data:
            finite(v, where)
    return data


def parse_values(option: str, text: str | None, limit: int) -> list[float] | None:
    """A list `2,2.5,3` or a range `start:stop:count` (count points, both ends included),
    of at most `limit` values."""
    import numpy as np

    if text is None:
        return None
    allowed = f"a list like 2,2.5,3 or a range start:stop:count like 2:4:9 (at most {limit})"
    try:
        if ":" in text:
            start, stop, count = text.split(":")
            n = int(count)
            if not 1 <= n <= limit:
                raise ValueError
            values = np.linspace(float(start), float(stop), n)
        else:
            values = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise InputError(option, text, allowed) from None
    if not 0 < values.size <= limit or not np.all(np.isfinite(values)):
        raise InputError(option, text, allowed)
    return values


def check_altitude(value: float, option: str = "--altitude") -> float:
    """An altitude option inside the flight envelope."""
    return in_range(option, value, *FLIGHT_ALTITUDES, " m")


def in_range(option: str, value: float, low: float, high: float, unit: str = "") -> float:
    """`value` if it lies in [low, high], else an InputError naming `option`."""
    if not (math.isfinite(value) and low <= value <= high):
        raise InputError(option, value, f"must be between {low:g} and {high:g}{unit}")
    return value


# --- output --------------------------------------------------------------------------------
def print_json(data: dict) -> None:
    """The result's `to_dict()` as JSON (refusing NaN and infinity)."""
    print(json.dumps(finite(data), indent=2, allow_nan=False))


def write_csv(path: Path | None, rows: Sequence[Mapping[str, Any]], option: str = "--csv") -> None:
    """Write rows atomically: either the whole file appears or none."""
    if path is None or not rows:
        return
    finite(list(rows))
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with atomic_path(path, field=option) as tmp, tmp.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=keys, restval="")
        writer.writeheader()
        writer.writerows(rows)


def title(name: str, what: str) -> str:
    """A table title with the system's name after it."""
    return f"{what} — {name}" if name else what


def quantity_table(heading: str, data: Mapping, quantities: Iterable[Quantity]) -> Table:
    """A three-column table (quantity, value, unit) of `data` as `quantities` describe it."""
    finite(dict(data))
    return text_table(heading, ((q.label, q.format(q.value(data)), q.unit) for q in quantities))


def text_table(heading: str, rows: Iterable[tuple[str, str, str]]) -> Table:
    """A three-column table of already formatted (label, value, unit) rows."""
    table = Table(title=Text(heading))
    table.add_column("quantity")
    table.add_column("value", justify="right")
    table.add_column("unit")
    for label, value, unit in rows:
        table.add_row(Text(label), Text(value), Text(unit))
    return table


def rows_table(
    heading: str,
    records: Iterable[Mapping],
    columns: Sequence[Quantity],
    note: Callable[[Mapping], str] | None = None,
    section_before: Callable[[Mapping], bool] | None = None,
) -> Table:
    """A table with one row per record and one column per quantity (heading with unit);
    `note` adds a last column of text, `section_before` a rule before some rows."""
    records = finite(list(records))
    table = Table(title=Text(heading))
    for q in columns:
        table.add_column(Text(q.column), justify="left" if q.key in ("item",) else "right")
    if note is not None:
        table.add_column("note")
    for r in records:
        if section_before is not None and section_before(r):
            table.add_section()
        cells = [Text(q.format(r.get(q.key))) for q in columns]
        if note is not None:
            cells.append(Text(note(r)))
        table.add_row(*cells)
    return table


def show(table: Table, *notes: str) -> None:
    """A table, with one-line notes under it."""
    out.print(table)
    for note in notes:
        if note:
            out.print(Text(note))


def plots():
    """The figure module, imported only when a plot is asked for (matplotlib is slow to load)."""
    from ramair.report import plots as module

    return module
