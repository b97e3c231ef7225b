"""ramair: ram-air parachute design, analysis and precision aerial delivery planning.

The specification is Lingard (1995), "Ram-Air Parachute Design"; equation numbers in the
docstrings are that paper's.
"""

from importlib import import_module

# The public API is imported on first use (PEP 562), so that `import ramair` and the command
# line start without loading NumPy, SciPy and numba until a name that needs them is used.
_SOURCES = {
    "AeroModel": "ramair.aero.model",
    "AirState": "ramair.environment.atmosphere",
    "AnalysisError": "ramair.errors",
    "AreaSweep": "ramair.steady.design",
    "Canopy": "ramair.system",
    "Deployment": "ramair.inflation",
    "DesignGrid": "ramair.steady.design",
    "DragBreakdown": "ramair.steady.design",
    "GlideResult": "ramair.steady.glide",
    "InputError": "ramair.errors",
    "LiftingLineResult": "ramair.aero.lifting_line",
    "LineSet": "ramair.system",
    "MaximumLD": "ramair.steady.design",
    "NoSolutionError": "ramair.errors",
    "Opening": "ramair.inflation",
    "ParachuteAero": "ramair.aero.parachute",
    "Payload": "ramair.system",
    "Polar": "ramair.aero.model",
    "ProfileDrag": "ramair.system",
    "RamairError": "ramair.errors",
    "Reefing": "ramair.inflation",
    "Rigging": "ramair.system",
    "Stage": "ramair.inflation",
    "System": "ramair.system",
    "SystemCoefficients": "ramair.aero.model",
    "WingAero": "ramair.aero.wing",
    "WingLoadingChart": "ramair.steady.glide",
    "alpha_for_lift": "ramair.aero.model",
    "drag_breakdown": "ramair.steady.design",
    "drag_breakdown_of": "ramair.steady.design",
    "glide": "ramair.steady.glide",
    "inflate": "ramair.inflation",
    "inflation_sweep": "ramair.inflation",
    "isa": "ramair.environment.atmosphere",
    "load_reefing": "ramair.inflation",
    "load_system": "ramair.system",
    "maximum_lift_to_drag": "ramair.steady.design",
    "polar": "ramair.aero.model",
    "solve_lifting_line": "ramair.aero.lifting_line",
    "steady_glide": "ramair.steady.glide",
    "sweep_area": "ramair.steady.design",
    "sweep_aspect_length": "ramair.steady.design",
    "wing_loading_chart": "ramair.steady.glide",
}


def __getattr__(name: str):
    if name == "__version__":
        # One source: pyproject.toml, through the installed package's metadata.
        from importlib.metadata import PackageNotFoundError, version

        try:
            return version("ramair")
        except PackageNotFoundError:  # a source tree that was never installed
            return "0+unknown"
    if name in _SOURCES:
        value = getattr(import_module(_SOURCES[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'ramair' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_SOURCES])


__all__ = [
    "AeroModel",
    "AirState",
    "AnalysisError",
    "AreaSweep",
    "Canopy",
    "Deployment",
    "DesignGrid",
    "DragBreakdown",
    "GlideResult",
    "InputError",
    "LiftingLineResult",
    "LineSet",
    "MaximumLD",
    "NoSolutionError",
    "Opening",
    "ParachuteAero",
    "Payload",
    "Polar",
    "ProfileDrag",
    "RamairError",
    "Reefing",
    "Rigging",
    "Stage",
    "System",
    "SystemCoefficients",
    "WingAero",
    "WingLoadingChart",
    "alpha_for_lift",
    "drag_breakdown",
    "drag_breakdown_of",
    "glide",
    "inflate",
    "inflation_sweep",
    "isa",
    "load_reefing",
    "load_system",
    "maximum_lift_to_drag",
    "polar",
    "solve_lifting_line",
    "steady_glide",
    "sweep_area",
    "sweep_aspect_length",
    "wing_loading_chart",
]
