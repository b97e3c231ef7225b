"""Files in and out: input files read safely, output files written whole or not at all.

Every input file ramair reads (system, scenario, reefing, mission TOML; canopy-table and
force-signature CSV; airfoil `.dat`) goes through `read_text`, so that a folder, a device,
a binary or non-UTF-8 file or an unreadable path ends in one `InputError` naming the field
the path came from, and a UTF-8 byte-order mark (as spreadsheets write) is accepted.

Every file ramair writes (CSV, PNG, HTML, JSON, TOML) goes through `atomic_path`: it is
written to a temporary file beside its target and renamed over it, so an interrupted or
failed run never leaves half a file, and it gets the mode a plain `open()` would give
(0666 less the umask) rather than the 0600 of a temporary file. `check_output_file` and
`check_output_folder` let a command refuse an output path before it does any work.
"""

from __future__ import annotations

import csv
import io
import os
import tempfile
import tomllib
from collections.abc import Iterator
from contextlib import ExitStack, contextmanager
from pathlib import Path
from typing import Any

from ramair.errors import InputError

#: Largest input file read, bytes: ramair's inputs are small hand-edited files.
MAX_INPUT_BYTES = 20_000_000


def read_text(path: str | Path, field: str = "file") -> str:
    """The text of an input file (UTF-8, a leading byte-order mark dropped).

    `field` names where the path came from (``file``, ``canopy.table``, ``--reefing``), for
    the error when it cannot be read.
    """
    path = Path(path)
    shown = str(path)
    try:
        if not path.exists():
            raise InputError(field, shown, "cannot be read: no such file")
        if path.is_dir():
            raise InputError(field, shown, "is a folder, not a file")
        if not path.is_file():
            raise InputError(field, shown, "is not a regular file")
        with path.open("rb") as fh:
            raw = fh.read(MAX_INPUT_BYTES + 1)
    except OSError as exc:
        raise InputError(field, shown, f"cannot be read ({exc.strerror or exc})") from None
    if len(raw) > MAX_INPUT_BYTES:
        raise InputError(field, shown, f"is larger than {MAX_INPUT_BYTES // 1_000_000} MB")
    if b"\x00" in raw:
        raise InputError(field, shown, "is a binary file, not text")
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(
            field, shown, f"is not UTF-8 text (byte {exc.start} is 0x{raw[exc.start]:02x})"
        ) from None


def load_toml(path: str | Path, field: str = "file") -> dict[str, Any]:
    """The mapping of a TOML input file, or an `InputError` saying why it is not one."""
    text = read_text(path, field)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(field, str(path), f"is not valid TOML ({exc})") from None


def read_csv_rows(path: str | Path, field: str) -> list[dict[str, str]]:
    """The rows of a CSV input file with a header line, as mappings of column to text.

    Column names and cells have surrounding spaces removed (``alpha_deg, CL`` reads as
    ``alpha_deg`` and ``CL``).
    """
    text = read_text(path, field)
    try:
        reader = csv.reader(io.StringIO(text, newline=""), skipinitialspace=True)
        lines = [row for row in reader if any(cell.strip() for cell in row)]
    except csv.Error as exc:
        raise InputError(field, str(path), f"is not valid CSV ({exc})") from None
    if not lines:
        return []
    header = [name.strip() for name in lines[0]]
    rows = []
    for k, row in enumerate(lines[1:], start=2):
        if len(row) != len(header):
            raise InputError(
                field, str(path), f"line {k} has {len(row)} values, the header {len(header)}"
            )
        rows.append({name: cell.strip() for name, cell in zip(header, row, strict=True)})
    return rows


def _default_mode() -> int:
    # The umask can only be read by setting it; it is put back at once.
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def check_output_file(
    path: str | Path, field: str = "-o", inputs: tuple[str | Path, ...] = ()
) -> Path:
    """Refuse an output file path before any work: its folder must exist and be writable,
    the path must not be a folder, a device or one of the run's `inputs`. `field` names the
    option (``--csv``). A symbolic link is followed: the file it points to is replaced."""
    path = Path(path)
    if path.is_dir():
        raise InputError(field, str(path), "is a folder; give a file name")
    if path.exists() and not path.is_file():
        # Renaming over it would replace a device such as /dev/null with a plain file.
        raise InputError(field, str(path), "is not a regular file (a device or a pipe)")
    for given in inputs:
        if path.exists() and Path(given).exists() and path.samefile(given):
            raise InputError(field, str(path), "is an input of this run; give another name")
    folder = path.parent
    if not folder.is_dir():
        raise InputError(field, str(path), "its folder does not exist")
    _check_writable(folder, field, path)
    return path


def check_output_folder(path: str | Path, field: str = "--out") -> Path:
    """Refuse an output folder before any work: it must be a folder or not exist yet (it is
    created when the results are written), and its nearest existing parent writable."""
    path = Path(path)
    if path.is_symlink() and not path.exists():
        raise InputError(field, str(path), "is a link to nothing (a broken symbolic link)")
    if path.exists() and not path.is_dir():
        raise InputError(field, str(path), "is a file; give a folder")
    existing = path
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(field, str(path), f"{existing} is a file, not a folder")
    _check_writable(existing, field, path)
    return path


def _check_writable(folder: Path, field: str, path: Path) -> None:
    # Trying is the only sure test: os.access says yes to root on read-only file systems.
    try:
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as exc:
        raise InputError(field, str(path), f"cannot be written ({exc.strerror or exc})") from None


@contextmanager
def atomic_path(path: str | Path, field: str = "-o") -> Iterator[Path]:
    """A temporary path to write to; on success it replaces `path`, on error it is removed.

    `field` names the option the path came from, for the error when it cannot be written.
    """
    path = Path(path)
    check_output_file(path, field)
    if path.is_symlink():
        path = path.resolve()
    try:
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".ramair-", suffix=path.suffix)
    except OSError as exc:
        raise InputError(field, str(path), f"cannot be written ({exc.strerror or exc})") from None
    os.close(fd)
    try:
        yield Path(tmp)
        os.chmod(tmp, _default_mode())
        os.replace(tmp, path)
    except OSError as exc:
        Path(tmp).unlink(missing_ok=True)
        raise InputError(field, str(path), f"cannot be written ({exc.strerror or exc})") from None
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextmanager
def atomic_paths(paths: dict[str, Path], field: str = "--out") -> Iterator[dict[str, Path]]:
    """Temporary paths for several output files that appear together or not at all.

    `paths` maps a name to its target; the context gives the same names with temporary
    paths. Every file is renamed into place only after all of them were written.
    """
    with ExitStack() as stack:
        yield {name: stack.enter_context(atomic_path(p, field)) for name, p in paths.items()}


def write_atomic(path: str | Path, data: str | bytes, field: str = "-o") -> None:
    """Write `data` (text as UTF-8) to `path` whole or not at all."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    with atomic_path(path, field) as tmp:
        tmp.write_bytes(raw)
