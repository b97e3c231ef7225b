"""`ramair warm-up`: compile every kernel once after installing."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import JsonFlag, command, print_json, show, text_table
from ramair.errors import InputError


@command(app, "warm-up", options={"examples": "--examples"})
def warm_up_cmd(
    examples: Annotated[
        Path | None,
        typer.Option(
            help="The examples folder of ramair's repository [default: found beside it].",
            show_default=False,
        ),
    ] = None,
    json_out: JsonFlag = False,
) -> None:
    """Compile every compiled kernel once (guided flight in the 6-DOF, 9-DOF and reduced
    plant, every guidance law, the batch integrator, openings, section panels) into
    numba's disk cache, so that the first real run does not wait: run it once after
    installing. Prints what each part took; a second run loads them from the cache."""
    from ramair.warmup import EXAMPLES, warm_up

    folder = examples or EXAMPLES
    if not Path(folder).is_dir():
        raise InputError("--examples", str(folder), "is not a folder (give ramair's examples/)")

    def progress(part: str) -> None:
        print(f"ramair: compiling {part} …", file=sys.stderr, flush=True)

    done = warm_up(folder, progress=None if json_out else progress)
    total = sum(d.seconds for d in done)
    if json_out:
        print_json(
            {"parts": [{"part": d.part, "seconds": d.seconds} for d in done], "seconds": total}
        )
        return
    rows = [(d.part, f"{d.seconds:.1f}", "s") for d in done]
    rows.append(("in all", f"{total:.1f}", "s"))
    show(text_table("Compiled (or loaded from numba's cache)", rows))
