"""Errors ramair raises: bad input, and analyses that cannot give an answer."""

from __future__ import annotations


class RamairError(Exception):
    """Base of every error ramair raises on purpose."""


class InputError(RamairError, ValueError):
    """An input value is not allowed.

    Parameters
    ----------
    field:
        Dotted name of the offending field as the user wrote it (``canopy.area``).
    value:
        The value that was given.
    allowed:
        What would have been accepted, in words (``a number > 0``).
    """

    def __init__(self, field: str, value: object, allowed: str) -> None:
        self.field = field
        self.value = value
        self.allowed = allowed
        shown = field if value is None else f"{field} = {shown_value(value)}"
        super().__init__(f"{shown}: {allowed}")


def shown_value(value: object) -> str:
    """A value as the user would have typed it: floats without conversion noise
    (1000.0, not 1000.0000000000001), long lists and texts shortened."""
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, float):
        # 12 significant digits drop the noise of a unit conversion (deg → rad → deg)
        return repr(float(f"{value:.12g}"))
    if isinstance(value, list | tuple):
        items = [shown_value(v) for v in value[:6]]
        return "[" + ", ".join(items) + (", …]" if len(value) > 6 else "]")
    if isinstance(value, dict):
        return "a table" if value else "an empty table"
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "…"


class AnalysisError(RamairError):
    """An analysis ran on valid input but has no answer (no trim, target out of range, ...)."""


class NoSolutionError(AnalysisError):
    """A requested condition cannot be reached by the model (e.g. a lift coefficient)."""


def check_keys(table: dict, allowed, where: str = "") -> None:
    """Refuse a key of a file's `table` that is not `allowed`, naming it as `where.key`."""
    for k in table:
        if k not in allowed:
            raise InputError(
                f"{where}.{k}" if where else k,
                table[k],
                f"unknown key; allowed: {', '.join(sorted(allowed))}",
            )
