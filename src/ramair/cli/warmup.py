"""`ramair warm-up`: compile every kernel once after installing."""

from __future__ import annotations

import sys

from ramair.cli.app import app
from ramair.cli.common import (
    ExamplesOption,
    JsonFlag,
    command,
    examples_folder,
    print_json,
    show,
    text_table,
)


@command(app, "warm-up", options={"examples": "--examples"})
def warm_up_cmd(
    examples: ExamplesOption = None,
    json_out: JsonFlag = False,
) -> None:
    """Compile every compiled kernel once (guided flight in the 6-DOF, 9-DOF and reduced
    plant, every guidance law, the batch integrator, openings, section panels) into
    numba's disk cache, so that the first real run does not wait: run it once after
    installing. Prints what each part took; a second run loads them from the cache."""
    from ramair.warmup import EXAMPLES, warm_up

    folder = examples_folder(examples, EXAMPLES)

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
