"""Design commands: polar, drag breakdown, design sweeps, section, system summary."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated

import typer

from ramair.cli.app import app
from ramair.cli.common import (
    CsvPath,
    JsonFlag,
    SystemFile,
    check_altitude,
    check_outputs,
    command,
    finite,
    in_range,
    inputs_of,
    load,
    parse_values,
    plot_option,
    plots,
    print_json,
    quantity_table,
    rows_table,
    show,
    title,
    warn,
    write_csv,
)
from ramair.errors import InputError

#: Angles of attack a polar may cover, deg, and its largest number of points.
POLAR_ALPHA_DEG = (-90.0, 90.0)
MAX_POLAR_POINTS = 10_000
#: Largest number of values on one axis of a design sweep, and of points in an A × R/b grid.
MAX_SWEEP_VALUES = 1_000
MAX_GRID_POINTS = 250_000


@command(app, "polar")
def polar_cmd(
    file: SystemFile,
    alpha_min_deg: Annotated[
        float, typer.Option(help="First angle of attack, deg (-90 to 90).")
    ] = -6.0,
    alpha_max_deg: Annotated[float, typer.Option(help="Last angle of attack, deg.")] = 20.0,
    alpha_step_deg: Annotated[
        float,
        typer.Option(help=f"Step in angle of attack, deg (at most {MAX_POLAR_POINTS:,} points)."),
    ] = 1.0,
    wing_alone: Annotated[
        bool, typer.Option("--wing-alone", help="The wing without lines, store or anhedral (§3).")
    ] = False,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Lift, drag and L/D against angle of attack: eqs (5)–(7), or (3)–(4) with --wing-alone."""
    import numpy as np

    from ramair.aero.model import Polar, polar
    from ramair.aero.table import system_aero
    from ramair.aero.wing import WingAero
    from ramair.steady.design import maximum_lift_to_drag

    in_range("--alpha-min-deg", alpha_min_deg, *POLAR_ALPHA_DEG, " deg")
    in_range("--alpha-max-deg", alpha_max_deg, *POLAR_ALPHA_DEG, " deg")
    if not 0 < alpha_step_deg <= 180.0:
        raise InputError("--alpha-step-deg", alpha_step_deg, "must be > 0 and at most 180")
    if not alpha_max_deg >= alpha_min_deg:
        raise InputError("--alpha-max-deg", alpha_max_deg, "must be >= --alpha-min-deg")
    span = (alpha_max_deg - alpha_min_deg) / alpha_step_deg  # inf for a subnormal step
    if not span < MAX_POLAR_POINTS:
        many = f"{math.floor(span + 1e-9) + 1:,}" if math.isfinite(span) else "too many"
        raise InputError(
            "--alpha-step-deg",
            alpha_step_deg,
            f"gives {many} angles; at most {MAX_POLAR_POINTS:,} (take a larger step)",
        )
    n = math.floor(span + 1e-9) + 1
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path)
    alpha = np.radians(alpha_min_deg + alpha_step_deg * np.arange(n))
    if wing_alone and system.canopy.table:
        raise InputError(
            "--wing-alone", True, "needs eqs (1)–(4): the system's canopy is a measured table"
        )
    model = WingAero.from_canopy(system.canopy) if wing_alone else system_aero(system)
    result = polar(model, alpha)
    best = maximum_lift_to_drag(model)
    rows = result.records()
    write_csv(csv_path, rows)
    if json_out:
        print_json({**result.to_dict(), "maximum": best.to_dict()})
    else:
        show(
            rows_table(
                title(system.name, "Wing alone polar" if wing_alone else "System polar"),
                rows,
                Polar.COLUMNS,
            ),
            f"maximum L/D {best.L_D:.3f} at α {math.degrees(best.alpha):.2f}°, CL {best.CL:.3f} "
            "(searched over α 0–30°; eqs (1)–(7) have no stall)",
        )


@command(app, "breakdown", options={"cl": "--cl", "CL": "--cl"})
def breakdown_cmd(
    file: SystemFile,
    cl: Annotated[float, typer.Option("--cl", help="Design lift coefficient.")] = 0.5,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Where the drag comes from at a design CL (the tables of §4.5)."""
    from ramair.steady.design import DragBreakdown, drag_breakdown

    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path)
    result = drag_breakdown(system, cl)
    rows = result.records()
    write_csv(csv_path, rows)
    if json_out:
        print_json(result.to_dict())
    else:
        show(
            rows_table(
                title(system.name, f"Drag breakdown at CL {result.CL:g}"),
                rows,
                DragBreakdown.COLUMNS,
                section_before=lambda r: r["item"] == "total",
            ),
            f"L/D {result.L_D:.3f} at α {math.degrees(result.alpha):.2f}°",
        )


@command(
    app,
    "sweep",
    options={
        "cl": "--cl",
        "CL": "--cl",
        "altitude": "--altitude",
        "canopy.inlet_height": "--inlet",
        "canopy.area": "--area",
        "canopy.aspect_ratio": "--aspect-ratio",
        "lines.length_ratio": "--length-ratio",
        "lines.per_area": "--lines-per-area",
        "lines_per_area": "--lines-per-area",
        "wing_loading": "--wing-loading",
        "L_D": "--ld",
    },
)
def sweep_cmd(
    file: SystemFile,
    aspect_ratio: Annotated[
        str | None,
        typer.Option(
            help="Aspect ratios, e.g. 2:4:5 (with --length-ratio; Figs 16–17).", metavar="LIST"
        ),
    ] = None,
    length_ratio: Annotated[
        str | None,
        typer.Option(help="Line length to span ratios R/b, e.g. 0.5:1:6.", metavar="LIST"),
    ] = None,
    area: Annotated[
        str | None,
        typer.Option(help="Canopy areas in m², e.g. 10:1000:12 (Figs 18–20).", metavar="LIST"),
    ] = None,
    inlet: Annotated[
        float | None,
        typer.Option(help="Inlet height h/c for --area [default: the file's].", show_default=False),
    ] = None,
    lines_per_area: Annotated[
        float | None,
        typer.Option(
            help="Lines per m² for --area (0 to 100) [default: 0.901, one per 1.11 m², §4.4].",
            show_default=False,
        ),
    ] = None,
    wing_loading: Annotated[
        str | None,
        typer.Option(help="Wing loadings in kg/m², e.g. 2:24:12 (Fig 22).", metavar="LIST"),
    ] = None,
    ld: Annotated[
        str | None,
        typer.Option(
            "--ld",
            help="L/D values for --wing-loading [default: the file's at --cl].",
            metavar="LIST",
        ),
    ] = None,
    cl: Annotated[float, typer.Option("--cl", help="Design lift coefficient.")] = 0.5,
    altitude: Annotated[
        float | None,
        typer.Option(
            help="Altitude for --wing-loading, m (ISA, -1000 to 30000) [default: 0].",
            show_default=False,
        ),
    ] = None,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """L/D at a design CL over A × R/b, or over area; or glide speeds over wing loading.

    Exactly one of: --aspect-ratio with --length-ratio; --area; --wing-loading. A list is
    2,2.5,3 or start:stop:count, at most 1,000 values (250,000 points in an A × R/b grid).
    """
    n = MAX_SWEEP_VALUES
    A = parse_values("--aspect-ratio", aspect_ratio, n)
    Rb = parse_values("--length-ratio", length_ratio, n)
    S = parse_values("--area", area, n)
    wl = parse_values("--wing-loading", wing_loading, n)
    lds = parse_values("--ld", ld, n)
    per_area = lines_per_area
    kinds = [
        k
        for k, given in (
            ("grid", A is not None or Rb is not None),
            ("area", S is not None),
            ("wing-loading", wl is not None),
        )
        if given
    ]
    if len(kinds) != 1:
        raise InputError(
            "sweep",
            ", ".join(kinds) or "nothing",
            "choose one: --aspect-ratio with --length-ratio, --area, or --wing-loading",
        )
    # Options of one kind of sweep are refused with another, rather than ignored.
    for option, value, kind in (
        ("--ld", ld, "wing-loading"),
        ("--altitude", altitude, "wing-loading"),
        ("--inlet", inlet, "area"),
        ("--lines-per-area", lines_per_area, "area"),
    ):
        if value is not None and kinds != [kind]:
            raise InputError(option, value, f"applies only to the --{kind} sweep")
    altitude = check_altitude(0.0 if altitude is None else altitude)
    if kinds == ["grid"]:
        if A is None or Rb is None:
            raise InputError(
                "--length-ratio" if Rb is None else "--aspect-ratio",
                None,
                "an A × R/b sweep needs both --aspect-ratio and --length-ratio",
            )
        if A.size * Rb.size > MAX_GRID_POINTS:
            raise InputError(
                "--aspect-ratio",
                aspect_ratio,
                f"with --length-ratio gives {A.size * Rb.size:,} points; "
                f"at most {MAX_GRID_POINTS:,}",
            )
    system = load(file)
    check_outputs(inputs_of(file, system), csv=csv_path)
    if system.canopy.table and kinds != ["wing-loading"]:
        warn(
            [
                "a design sweep changes the geometry, so it uses eqs (5)–(7), not the measured "
                f"canopy table {system.canopy.table}"
            ]
        )
    if kinds == ["grid"]:
        _sweep_grid(system, A, Rb, cl, json_out, csv_path)
    elif kinds == ["area"]:
        _sweep_area(system, S, cl, inlet, _lines_per_area(per_area), json_out, csv_path)
    else:
        _sweep_wing_loading(system, wl, lds, cl, altitude, json_out, csv_path)


def _lines_per_area(value: float | None) -> float:
    from ramair.steady.design import LINES_PER_AREA

    if value is None:
        return LINES_PER_AREA
    return in_range("--lines-per-area", value, 0.0, 100.0)


def _sweep_grid(system, A, Rb, cl, json_out, csv_path) -> None:
    from rich.table import Table

    from ramair.steady.design import sweep_aspect_length

    grid = sweep_aspect_length(system, A, Rb, cl)
    finite(grid.to_dict())
    write_csv(csv_path, grid.records())
    if json_out:
        print_json(grid.to_dict())
    else:
        best = grid.best()
        table = Table(title=title(system.name, f"L/D at CL {cl:g}: A (rows) × R/b (columns)"))
        table.add_column("A \\ R/b", justify="right")
        for r in Rb:
            table.add_column(f"{r:g}", justify="right")
        for i, a in enumerate(A):
            table.add_row(f"{a:g}", *(f"{v:.3f}" for v in grid.L_D[i]))
        show(
            table,
            f"best: A {best['aspect_ratio']:g}, R/b {best['length_ratio']:g}, "
            f"L/D {best['L_D']:.3f}",
        )


def _sweep_area(system, S, cl, inlet, lines_per_area, json_out, csv_path) -> None:
    from ramair.steady.design import AreaSweep, sweep_area

    sweep = sweep_area(system, S, cl, inlet, lines_per_area)
    rows = sweep.records()
    write_csv(csv_path, rows)
    if json_out:
        print_json(sweep.to_dict())
    else:
        show(
            rows_table(
                title(
                    system.name,
                    f"L/D at CL {cl:g} against area, inlet {sweep.inlet_height:g}c, "
                    f"{lines_per_area:.3g} lines/m²",
                ),
                rows,
                AreaSweep.COLUMNS,
            )
        )


def _sweep_wing_loading(system, wl, lds, cl, altitude, json_out, csv_path) -> None:
    from rich.table import Table

    from ramair.steady.design import system_wing_loading_chart

    chart = system_wing_loading_chart(system, wl, lds, cl, altitude)
    finite(chart.to_dict())
    write_csv(csv_path, chart.records())
    if json_out:
        print_json(chart.to_dict())
    else:
        table = Table(title=f"Glide speeds at CL {cl:g}, {altitude:g} m: u / w (m/s)")
        table.add_column("W/S (kg/m²)", justify="right")
        for l_d in chart.L_D:
            table.add_column(f"L/D {l_d:.3g}", justify="right")
        for i, m in enumerate(chart.wing_loading):
            table.add_row(
                f"{m:g}",
                *(f"{chart.u[i, j]:.1f} / {chart.w[i, j]:.2f}" for j in range(chart.L_D.size)),
            )
        show(table)


@command(
    app,
    "section",
    options={
        "canopy.section.thickness": "--thickness",
        "canopy.section.inlet": "--inlet",
        "canopy.section.cut_angle_deg": "--cut-angle-deg",
        "canopy.section.panels": "--panels",
    },
)
def section_cmd(
    name: Annotated[
        str,
        typer.Argument(
            help="Section: clarky, ls417, naca + 4 digits (naca4412), or a .dat file "
            "(Selig or Lednicer order).",
            metavar="NAME",
        ),
    ],
    thickness: Annotated[
        float | None,
        typer.Option(help="Scale the ordinates to this maximum thickness t/c (0.02 to 0.6)."),
    ] = None,
    inlet: Annotated[
        float | None,
        typer.Option(help="Cut an open nose of this inlet height h/c (0 to 0.5; ram-air)."),
    ] = None,
    cut_angle_deg: Annotated[
        float,
        typer.Option(
            help="Inlet cut angle to the chord normal, deg (-60 to 60; +: lower lip aft)."
        ),
    ] = 0.0,
    panels: Annotated[int, typer.Option(help="Number of vortex panels (20 to 2000).")] = 200,
    plot: Annotated[Path | None, plot_option("CL–α, Cm–α and Cp plots")] = None,
    json_out: JsonFlag = False,
    csv_path: CsvPath = None,
) -> None:
    """Section a0, αZL and Cm0 by linear-vortex panels, open-nosed with --inlet (§3.2, Fig 4)."""
    from ramair.aero.section import SectionCharacteristics, named_section
    from ramair.system import SectionSpec

    # The same limits as a system file's canopy.section.
    SectionSpec(name, thickness, inlet, math.radians(cut_angle_deg), panels)
    check_outputs((Path(name),), csv=csv_path, plot=plot)
    ch = named_section(name, thickness, inlet, math.radians(cut_angle_deg), panels)
    data = finite(ch.to_dict())  # before any file is written
    if plot is not None:
        plots().save_figure(plots().section_figure(ch), plot)
    write_csv(csv_path, ch.records())
    if json_out:
        print_json(data)
    else:
        show(
            quantity_table(
                f"Section {ch.name} — {ch.n_panels} linear-vortex panels",
                data,
                SectionCharacteristics.QUANTITIES,
            ),
            f"a0 fitted over α {ch.fit_range[0]:g}° to {ch.fit_range[1]:g}°; "
            "stagnation point of the closed outline",
        )


@command(app, "system")
def system_cmd(file: SystemFile, json_out: JsonFlag = False) -> None:
    """Check a system file and show its derived geometry (span, chord, D0, anhedral,
    loading) and the section data the models will use, and where they came from."""
    from ramair.aero.summary import SystemSummary, system_summary
    from ramair.quantities import whole

    system = load(file)
    summary = system_summary(system)
    if json_out:
        print_json(summary.to_dict())
        return
    # 5229 kg, not 5229.000 kg: a whole number is shown as one
    derived = {k: whole(v) for k, v in summary.derived.items()}
    show(
        quantity_table(title(system.name, "System"), derived, SystemSummary.QUANTITIES),
        section_source(system, file),
    )


#: The keys of a system file's [canopy] that type the section data in, and their symbols.
SECTION_KEYS = (("lift_slope_2d", "a0"), ("alpha_zero_lift_deg", "αZL"), ("cm0", "Cm0"))


def section_source(system, file: Path) -> str:
    """Where the canopy's aerodynamic data came from, in words: a measured table, the panel
    method on a named section, or numbers typed in (or left at the §3.2 defaults)."""
    canopy = system.canopy
    if canopy.table:
        from ramair.aero.table import CanopyTable

        t = CanopyTable.read_csv(canopy.table)
        return (
            f"canopy data: measured, the table {Path(canopy.table).name} named in the system "
            f"file ({t.alpha.size} angles of attack × {t.brake.size} brake deflections)"
        )
    if canopy.section is not None:
        return "section data: computed by the panel method (§3.2): " + _section_words(
            canopy.section
        )
    from ramair.files import load_toml

    typed = load_toml(file).get("canopy", {})
    values = {
        "a0": f"a0 {canopy.lift_slope_2d:g} /rad",
        "αZL": f"αZL {math.degrees(canopy.alpha_zero_lift):g}°",
        "Cm0": "no Cm0" if canopy.cm0 is None else f"Cm0 {canopy.cm0:g}",
    }
    given = [values[s] for key, s in SECTION_KEYS if key in typed]
    defaults = [values[s] for key, s in SECTION_KEYS[:2] if key not in typed]
    words = "section data: " + (
        f"given in the system file ({', '.join(given)})" if given else "none in the system file"
    )
    if defaults:
        are = "is" if len(defaults) == 1 else "are"
        words += f"; {' and '.join(defaults)} {are} the §3.2 defaults"
    if canopy.cm0 is None:
        words += "; no Cm0 (give canopy.cm0 for trim, brakes and the dynamics)"
    return words


def _section_words(spec) -> str:
    """A canopy.section as a designer says it: 'Clark Y 18 %, open nose 0.14c, 200 panels'."""
    from ramair.aero.airfoils import ALIASES, BUILTIN

    key = ALIASES.get(spec.airfoil.lower(), spec.airfoil.lower())
    if key in BUILTIN:
        name = BUILTIN[key][1].split(",")[0]  # "Clark Y, 11.7 % thick (UIUC database)"
    elif key.startswith("naca"):
        name = "NACA " + key[-4:]
    else:
        name = Path(spec.airfoil).name  # a .dat file
    parts = [name + (f" {100 * spec.thickness:.3g} %" if spec.thickness else " as drawn")]
    parts.append("closed nose" if spec.inlet is None else f"open nose {spec.inlet:g}c")
    if spec.cut_angle:
        parts.append(f"inlet cut {math.degrees(spec.cut_angle):g}°")
    parts.append(f"{spec.panels} panels")
    return ", ".join(parts)
