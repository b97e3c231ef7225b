"""What a result's numbers are: each key of its `to_dict()` with a label, a unit and a format.

Results declare their quantities once (`QUANTITIES` for one-row results, `COLUMNS` for
tables of rows), and the command line, CSV files and reports build their tables from that
declaration instead of restating labels and units per command.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Quantity:
    """One number of a result: its `to_dict()` key, its label, unit and decimal places.

    key: a dotted key reads a nested mapping (``travel.vertical``); digits: None for the
    shortest form (``%g``); heading: a short column heading for tables of rows (default: the label).
    """

    key: str
    label: str
    unit: str = ""
    digits: int | None = 4
    heading: str = ""

    def format(self, value: object) -> str:
        """The value as a table shows it; integers as they are, a missing value as '—'."""
        if value is None:
            return "—"
        if isinstance(value, bool):
            return "yes" if value else "no"
        if isinstance(value, int):
            return str(value)
        if isinstance(value, str):
            return value
        x = float(value)
        if not math.isfinite(x):
            return "—"
        return f"{x:g}" if self.digits is None else f"{x:.{self.digits}f}"

    @property
    def column(self) -> str:
        """The column heading with its unit."""
        head = self.heading or self.label
        return f"{head} ({self.unit})" if self.unit else head

    def value(self, data: dict) -> object:
        """This quantity's value in a `to_dict()` mapping."""
        for part in self.key.split("."):
            data = data[part]
        return data


#: Shorthand for `Quantity`, so that declarations read as one line each.
quantity = Quantity


def whole(value: object) -> object:
    """A float that is a whole number as an int, so that a table shows 5229 kg, not
    5229.000 kg; anything else unchanged."""
    if isinstance(value, float) and math.isfinite(value) and value.is_integer():
        return int(value) if abs(value) < 1e15 else value
    return value
