"""Static figures (matplotlib, no display needed): axes labelled with units."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from ramair.aero.section import SectionCharacteristics
from ramair.files import atomic_path
from ramair.steady.trim import ground_gamma_deg


def save_figure(fig, path: str | Path) -> None:
    """Write a figure atomically (PNG, or whatever the suffix says) and close it."""
    path = Path(path)
    try:
        with atomic_path(path, field="--plot") as tmp:
            fig.savefig(tmp, format=path.suffix[1:] or "png", dpi=120, bbox_inches="tight")
    finally:
        plt.close(fig)


def section_figure(ch: SectionCharacteristics, cp_alphas_deg=(0.0, 5.0, 10.0)):
    """Fig 4 and more: C_L and C_m against α with the fitted line, and C_p over the chord."""
    fig, (ax_cl, ax_cp) = plt.subplots(1, 2, figsize=(12, 4.8))
    a_deg = np.degrees(ch.alpha)
    ax_cl.plot(a_deg, ch.CL, "o-", ms=3, label="$C_L$ (panel solution)")
    fit = ch.a0 * (ch.alpha - ch.alpha_zero_lift)
    ax_cl.plot(
        a_deg,
        fit,
        "--",
        lw=1,
        label=f"$a_0$ = {ch.a0:.2f} /rad, $\\alpha_{{ZL}}$ = {np.degrees(ch.alpha_zero_lift):.2f}°",
    )
    ax_cl.plot(a_deg, ch.Cm, "s-", ms=3, label="$C_m$ about c/4")
    ax_cl.axhline(0.0, color="0.6", lw=0.8)
    ax_cl.set_xlabel("angle of attack α (deg)")
    ax_cl.set_ylabel("section coefficient")
    ax_cl.set_title(ch.name)
    ax_cl.grid(True, alpha=0.3)
    ax_cl.legend(fontsize=8)

    sol = ch.solution
    x = sol.panels.midpoints[:, 0]
    cp_out, cp_in = sol.pressure(np.radians(np.asarray(cp_alphas_deg)))
    for k, a in enumerate(cp_alphas_deg):
        (line,) = ax_cp.plot(x, cp_out[k], "-", lw=1.2, label=f"α {a:g}°, outer surface")
        if not sol.panels.closed:
            ax_cp.plot(
                x, cp_in[k], ":", lw=1.0, color=line.get_color(), label=f"α {a:g}°, inside the cell"
            )
    # The open nose's lips are free edges of the sheet, where the suction is singular
    # (§3.3 notes "the large values of suction near the upper lip"): clip the axis there.
    values = np.concatenate(
        [cp_out.ravel(), cp_in.ravel()] if not sol.panels.closed else [cp_out.ravel()]
    )
    low = max(float(np.percentile(values, 1.0)), -8.0)
    ax_cp.set_ylim(1.2, low - 0.3)
    clipped = "; lip suction peaks clipped" if np.min(values) < low else ""
    ax_cp.set_xlabel("x/c")
    ax_cp.set_ylabel("pressure coefficient $C_p$")
    ax_cp.set_title(f"pressure distribution (suction upwards{clipped})")
    ax_cp.grid(True, alpha=0.3)
    ax_cp.legend(fontsize=7, ncol=2, loc="upper right")
    inset = ax_cp.inset_axes([0.45, 0.5, 0.52, 0.22])
    nodes = sol.panels.nodes
    inset.plot(nodes[:, 0], nodes[:, 1], "k-", lw=1)
    inset.set_aspect("equal")
    inset.axis("off")
    return fig


#: Said once in a legend whose curves are dashed beyond the stall.
BEYOND_STALL = "dashed: beyond the stall"


def stall_pieces(x, y, margin) -> list[tuple[np.ndarray, np.ndarray, bool]]:
    """A curve cut where `margin` (α − α_stall: > 0 beyond the stall) changes sign, as
    (x, y, stalled) pieces; each cut is interpolated onto the stall so the pieces join
    there rather than at the nearest sample."""
    x, y, m = (np.asarray(v, dtype=float) for v in (x, y, margin))
    pieces = []
    xs, ys = [x[0]], [y[0]]
    for i in range(1, x.size):
        if (m[i] > 0) != (m[i - 1] > 0):
            f = m[i - 1] / (m[i - 1] - m[i])
            xc, yc = x[i - 1] + f * (x[i] - x[i - 1]), y[i - 1] + f * (y[i] - y[i - 1])
            pieces.append((np.array([*xs, xc]), np.array([*ys, yc]), bool(m[i - 1] > 0)))
            xs, ys = [xc], [yc]
        xs.append(x[i])
        ys.append(y[i])
    pieces.append((np.array(xs), np.array(ys), bool(m[-1] > 0)))
    return pieces


def largest_unstalled(x, y, margin) -> tuple[float, float]:
    """The (x, y) of the largest y over exactly the points `plot_stall` draws solid, the
    point interpolated onto the stall included: a grid point at the stall to rounding must
    not decide, by the last bit of its margin, which value is marked."""
    solid = [(px, py) for px, py, stalled in stall_pieces(x, y, margin) if not stalled]
    if not solid:
        raise ValueError("the whole curve lies beyond the stall")
    px = np.concatenate([p for p, _ in solid])
    py = np.concatenate([q for _, q in solid])
    k = int(np.argmax(py))
    return float(px[k]), float(py[k])


def plot_stall(ax, x, y, margin, label: str | None = None, **style) -> tuple[str, bool]:
    """Plot y against x solid before the stall and dashed beyond it (see `stall_pieces`),
    in one colour under one legend entry; returns the colour and whether any of the curve
    lies beyond the stall."""
    pieces = stall_pieces(x, y, margin)
    # the legend shows the curve as it looks where the model holds
    named = next((k for k, (_, _, stalled) in enumerate(pieces) if not stalled), 0)
    color = style.pop("color", None)
    for k, (px, py, stalled) in enumerate(pieces):
        (line,) = ax.plot(
            px,
            py,
            "--" if stalled else "-",
            color=color,
            label=label if k == named else "_nolegend_",
            **style,
        )
        color = line.get_color()
    return color, any(stalled for _, _, stalled in pieces)


def moment_curves_figure(curves, title: str | None = "", conditions: str = ""):
    """Figs 27–30, 34–35: C_M about the canopy quarter chord against α for several μ.

    title: the axes title ("" a default naming the brakes; None none, for a caller that
    titles the figure itself); conditions: put before the legend's title."""
    fig, ax = plt.subplots(figsize=(7.5, 5))
    a_deg = np.degrees(curves.alpha)
    beyond = False
    for mu, cm in zip(np.degrees(curves.rigging), curves.CM, strict=True):
        color, stalled = plot_stall(
            ax, a_deg, cm, curves.alpha - curves.stall_alpha, f"μ = {mu:g}°", lw=1.4
        )
        beyond |= stalled
        s = np.sign(cm)
        for i in np.flatnonzero((s[:-1] > 0) & (s[1:] <= 0)):  # stable trims
            a0 = a_deg[i] - cm[i] * (a_deg[i + 1] - a_deg[i]) / (cm[i + 1] - cm[i])
            ax.plot(a0, 0.0, "o", color=color, ms=5)
    ax.axhline(0.0, color="0.4", lw=0.8)
    ax.axvline(np.degrees(curves.stall_alpha), color="0.5", ls="--", lw=1)
    ax.annotate(
        "stall",
        (np.degrees(curves.stall_alpha), ax.get_ylim()[1]),
        fontsize=8,
        color="0.4",
        ha="left",
        va="top",
        xytext=(3, -3),
        textcoords="offset points",
    )
    ax.set_xlabel("angle of attack α (deg)")
    ax.set_ylabel("system pitching moment $C_M$ about c/4")
    if title is not None:
        ax.set_title(title or f"pitching moment, brakes {np.degrees(curves.brake):g}°")
    ax.grid(True, alpha=0.3)
    notes = [conditions] if conditions else []
    notes.append("rigging angle (dots: stable trims" + (f"; {BEYOND_STALL})" if beyond else ")"))
    ax.legend(fontsize=8, title="\n".join(notes), title_fontsize=8)
    return fig


def brake_sweep_figure(sweep, title: str = ""):
    """Figs 31–33 and 36: trim coefficients, angles and speeds against brake deflection."""
    rows = [(np.degrees(d), t) for d, t in zip(sweep.brakes, sweep.trims, strict=True) if t]
    d = np.array([r[0] for r in rows])

    def col(name):
        return np.array([getattr(t, name) for _, t in rows])

    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    ax = axes[0, 0]
    ax.plot(d, col("CL"), label="$C_L$")
    ax.plot(d, col("CD"), label="$C_D$")
    ax.plot(d, col("CL") / col("CD"), label="L/D")
    ax.set_ylabel("coefficient, L/D")
    ax.set_title("Fig 31: lift, drag and L/D")
    ax = axes[0, 1]
    ax.plot(d, np.degrees(col("alpha")), label="α")
    ax.plot(d, np.degrees(col("gamma")), label="γ")
    ax.plot(d, np.degrees(col("theta")), label="θ")
    ax.set_ylabel("angle (deg)")
    ax.set_title("Fig 32: trim angles")
    ax = axes[1, 0]
    ax.plot(d, col("V"), label="V")
    ax.plot(d, col("u"), label="u (horizontal)")
    ax.plot(d, col("w"), label="w (rate of descent)")
    ax.set_ylabel("speed (m/s)")
    ax.set_title("Fig 33: flight speeds")
    ax = axes[1, 1]
    ax.plot(d, ground_gamma_deg([t for _, t in rows]), label="over the ground")
    ax.plot(d, np.degrees(col("gamma")), "--", label="through the air")
    hw = rows[0][1].headwind if rows else 0.0
    ax.set_ylabel("glide angle (deg)")
    ax.set_title(f"Fig 36: glide angle, {hw:g} m/s head wind")
    stalled = [t.stalled for _, t in rows]
    for a in axes.ravel():
        a.set_xlabel("brake deflection δ (deg)")
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
        if any(stalled):
            first = d[int(np.argmax(stalled))]
            a.axvspan(first, d.max(), color="0.85", zorder=0)
    if title:
        fig.suptitle(title + ("  (shaded: trim beyond the stall)" if any(stalled) else ""))
    fig.tight_layout()
    return fig


def time_history_figure(cols: dict, title: str = ""):
    """Figs 37–52: speeds, angles, brakes and height against time."""
    t = cols["t"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 8), sharex=True)
    ax = axes[0, 0]
    ax.plot(t, cols["u"], label="u payload (horizontal)")
    ax.plot(t, cols["w"], label="w payload (descent)")
    ax.plot(t, cols["canopy_u"], "--", lw=1, label="u canopy")
    ax.plot(t, cols["canopy_w"], "--", lw=1, label="w canopy")
    ax.set_ylabel("speed (m/s)")
    ax = axes[0, 1]
    ax.plot(t, cols["alpha_deg"], label="α")
    ax.plot(t, cols["theta_deg"], label="θ (payload)")
    ax.plot(t, cols["gamma_deg"], label="γ")
    ax.plot(t, cols["phi_deg"], ":", label="φ (bank)")
    if "theta_r_deg" in cols:  # the 9-DOF's payload against the canopy
        ax.plot(t, cols["theta_r_deg"], "-.", lw=1, label="θ_r (payload to canopy)")
        ax.plot(t, cols["psi_r_deg"], "--", lw=1, label="ψ_r (riser twist)")
    ax.set_ylabel("angle (deg)")
    ax = axes[1, 0]
    ax.plot(t, cols["brake_left_deg"], label="left brake")
    ax.plot(t, cols["brake_right_deg"], "--", label="right brake")
    ax.plot(t, cols["r_deg_s"], ":", label="yaw rate r (deg/s)")
    ax.set_ylabel("deflection (deg), rate (deg/s)")
    ax = axes[1, 1]
    ax.plot(t, cols["h"], label="payload height")
    ax.set_ylabel("height (m)")
    for a in axes.ravel():
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    for a in axes[1]:
        a.set_xlabel("time (s)")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def flight_figure(cols: dict, result, title: str = ""):
    """A guided drop: the track on the map (north against east, km) by phase with the
    target and the touchdown; height, brakes and ground speed against time."""
    import numpy as np

    t = np.asarray(cols["t"])
    north, east = np.asarray(cols["north_m"]) / 1000, np.asarray(cols["east_m"]) / 1000
    phase = np.asarray(cols["phase"])
    fig = plt.figure(figsize=(12, 8))
    grid = fig.add_gridspec(3, 2, width_ratios=(1.1, 1))
    ax = fig.add_subplot(grid[:, 0])
    from ramair.mission.gnc.layout import PHASE_NAMES

    flown = [(k, name) for k, name in enumerate(PHASE_NAMES) if np.any(phase == name)]
    for k, name in flown:
        sel = phase == name
        ax.plot(east[sel], north[sel], ".", ms=1.5, color=f"C{k}")
    ax.plot(0, 0, "kx", ms=10, mew=2)
    ax.plot(east[-1], north[-1], "o", mfc="none", mec="C3", ms=9)
    ax.set_xlabel("east of the target (km)")
    ax.set_ylabel("north of the target (km)")
    ax.set_aspect("equal", adjustable="datalim")
    miss = result.to_dict()["miss_m"]
    ax.set_title(f"track — miss {miss:.0f} m", fontsize=10)
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], ls="", marker="o", ms=5, color=f"C{k}", label=name) for k, name in flown
    ]
    handles += [
        Line2D([], [], ls="", marker="x", ms=8, mew=2, color="k", label="target"),
        Line2D([], [], ls="", marker="o", mfc="none", mec="C3", ms=8, label="touchdown"),
    ]
    ax.legend(handles=handles, fontsize=8)
    ax.grid(True, alpha=0.3)
    ax = fig.add_subplot(grid[0, 1])
    ax.plot(t, cols["height_m"], label="payload height")
    ax.set_ylabel("height (m)")
    ax = fig.add_subplot(grid[1, 1], sharex=ax)
    ax.plot(t, cols["brake_left_deg"], label="left brake")
    ax.plot(t, cols["brake_right_deg"], "--", label="right brake")
    ax.set_ylabel("deflection (deg)")
    ax = fig.add_subplot(grid[2, 1], sharex=ax)
    ax.plot(t, cols["ground_speed"], label="ground speed")
    ax.plot(t, cols["w"], label="rate of descent w")
    ax.set_ylabel("speed (m/s)")
    ax.set_xlabel("time from release (s)")
    for a in fig.axes[1:]:
        a.grid(True, alpha=0.3)
        a.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def montecarlo_figure(rows: list[dict], accuracy, title: str = ""):
    """A Monte Carlo study: the landing points about the target with the CEP50 and CEP90
    circles and the mean point of impact; the miss distances' histogram with both CEPs."""
    import numpy as np

    landed = [r for r in rows if r["status"] == "landed"]
    east = np.array([r["east_m"] for r in landed])
    north = np.array([r["north_m"] for r in landed])
    miss = np.array([r["miss_m"] for r in landed])
    fig, (ax, hx) = plt.subplots(1, 2, figsize=(12, 5.5), gridspec_kw={"width_ratios": (1.1, 1)})
    ax.plot(east, north, ".", ms=3, color="C0", alpha=0.6, label=f"touchdowns ({len(landed)})")
    circle = np.linspace(0.0, 2.0 * np.pi, 200)
    for radius, name, color in (
        (accuracy.cep50, "CEP50", "C2"),
        (accuracy.cep90, "CEP90", "C3"),
    ):
        if radius is not None:
            ax.plot(radius * np.sin(circle), radius * np.cos(circle), color=color,
                    label=f"{name} {radius:.0f} m")  # fmt: skip
    ax.plot(0, 0, "kx", ms=10, mew=2, label="target")
    if accuracy.mpi_north is not None:
        ax.plot(accuracy.mpi_east, accuracy.mpi_north, "+", color="C1", ms=12, mew=2,
                label="mean point of impact")  # fmt: skip
    ax.set_xlabel("east of the target (m)")
    ax.set_ylabel("north of the target (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    lost = accuracy.n - accuracy.landed
    ax.set_title(
        f"landing points — {accuracy.within_100m:.0%} within 100 m"
        + (f"; {lost} of {accuracy.n} did not land" if lost else ""),
        fontsize=10,
    )
    hx.hist(miss, bins=max(10, min(60, len(miss) // 10)), color="C0", alpha=0.8)
    for radius, name, color in ((accuracy.cep50, "CEP50", "C2"), (accuracy.cep90, "CEP90", "C3")):
        if radius is not None:
            hx.axvline(radius, color=color, label=f"{name} {radius:.0f} m")
    hx.set_xlabel("miss distance (m)")
    hx.set_ylabel("drops")
    hx.grid(True, alpha=0.3)
    hx.legend(fontsize=8)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def force_steps_broken(t, force):
    """The force history with a NaN between the two rows the integrator records at a step
    of the force law (left and right limits at one time, e.g. where a stage's inflation ends
    and the added mass stops growing): drawn as a break, not as a vertical line through
    forces the lines never carried."""
    t, force = np.asarray(t, dtype=float), np.asarray(force, dtype=float)
    steps = np.flatnonzero(np.diff(t) == 0.0) + 1
    return np.insert(t, steps, np.nan), np.insert(force, steps, np.nan)


#: Headroom above the highest force for the peaks' labels, as a fraction of the force range:
#: a label sits 4 pt above its peak and is about 10 pt tall, ~7 % of the panel's height.
PEAK_LABEL_ROOM = 0.15
#: The top of the figure left free for a title added by the caller (reproduce titles every
#: figure after drawing it), as a fraction of the figure's height.
TITLE_ROOM = 0.05


def opening_figure(cols: dict, peaks, weight: float, title: str = ""):
    """Figs 56–57: line force against time with each stage's peak (and the payload's load in
    g, for a suspended weight `weight` N); speed, path angle and the canopy's open fraction."""
    t = cols["t"]
    fig, (ax_f, ax_v) = plt.subplots(2, 1, figsize=(9, 7.5), sharex=True)
    broken = force_steps_broken(t, cols["force_N"])
    steps = np.isnan(broken[0]).any()
    label = "line force" + (" (breaks: its steps as a stage opens fully)" if steps else "")
    ax_f.plot(broken[0], broken[1] / 1000.0, label=label)
    for p in peaks:
        ax_f.plot(p.time_s, p.force_N / 1000.0, "o", color="C3")
        ax_f.annotate(
            f"stage {p.stage}: {p.force_N / 1000.0:.1f} kN",
            (p.time_s, p.force_N / 1000.0),
            textcoords="offset points",
            xytext=(6, 4),
            fontsize=8,
        )
    low, high = ax_f.get_ylim()
    ax_f.set_ylim(low, high + PEAK_LABEL_ROOM * (high - low))  # the labels inside the panel
    ax_f.set_ylabel("force (kN)")
    ax_g = ax_f.twinx()
    ax_g.set_ylim(np.array(ax_f.get_ylim()) * 1000.0 / weight)
    ax_g.set_ylabel("payload load (g)")
    ax_v.plot(t, cols["speed"], label="speed (m/s)")
    ax_v.plot(t, cols["gamma_deg"], label="flight-path angle below horizontal (deg)")
    ax_v.set_ylabel("speed (m/s), angle (deg)")
    ax_a = ax_v.twinx()
    ax_a.plot(t, cols["area_fraction"], ":", color="C2", label="open fraction of S0", clip_on=False)
    ax_a.set_ylabel("open fraction of S0")
    # fully open is 1; an overshoot of the force-coefficient method's C_F/C_F,steady would
    # lift the top rather than be cut off
    ax_a.set_ylim(0.0, max(1.0, float(np.nanmax(cols["area_fraction"]))))
    ax_v.set_xlabel("time from line stretch (s)")
    for a in (ax_f, ax_v):
        a.grid(True, alpha=0.3)
    ax_f.legend(fontsize=8, loc="upper right")
    lines = ax_v.get_legend_handles_labels()
    extra = ax_a.get_legend_handles_labels()
    # below the panel: the open fraction runs along its top once the canopy is open
    ax_v.legend(
        lines[0] + extra[0],
        lines[1] + extra[1],
        fontsize=8,
        loc="upper center",
        bbox_to_anchor=(0.5, -0.14),
        ncol=3,
    )
    if title:
        fig.suptitle(title)
        fig.tight_layout()
    else:
        fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - TITLE_ROOM))
    return fig


def plan_figure(plan, title: str = ""):
    """A planned drop: the map view (footprint and rings, release point, CARP, target, drift
    path; metres north and east of the target) beside the wind profile and the canopy's
    horizontal airspeed against altitude."""
    from ramair.environment.wind import to_meteorological
    from ramair.mission.export import drift_path, rings

    fig, (ax_m, ax_w) = plt.subplots(
        1, 2, figsize=(13, 6.6), gridspec_kw={"width_ratios": [1.3, 1]}
    )
    theta = np.linspace(0.0, 2 * np.pi, 145)
    centre = plan.footprint_centre
    for k, r in enumerate(rings(plan)):
        c = r["centre"]
        ax_m.plot(
            (c[1] + r["radius_m"] * np.sin(theta)) / 1000,
            (c[0] + r["radius_m"] * np.cos(theta)) / 1000,
            ":",
            color="0.5",
            lw=0.9,
            label="cone: where the target is still in reach at a height" if k == 0 else None,
        )
        ax_m.annotate(
            f"{r['height_m'] / 1000:.1f} km",
            (
                (c[1] + r["radius_m"] * np.sin(0.6)) / 1000,
                (c[0] + r["radius_m"] * np.cos(0.6)) / 1000,
            ),
            fontsize=7,
            color="0.4",
        )
    ax_m.plot(
        (centre[1] + plan.footprint_radius * np.sin(theta)) / 1000,
        (centre[0] + plan.footprint_radius * np.cos(theta)) / 1000,
        color="C0",
        label=f"footprint, R {plan.footprint_radius / 1000:.1f} km",
    )
    if plan.lar is not None:
        from ramair.frames import geodetic_to_ned

        lar = geodetic_to_ned(
            plan.lar[:, 0], plan.lar[:, 1], plan.mission.target.altitude, plan.mission.target
        )
        ax_m.fill(
            lar[:, 1] / 1000,
            lar[:, 0] / 1000,
            color="C2",
            alpha=0.12,
            label="LAR: release points that reach the target",
        )
    path = drift_path(plan)
    if plan.phase.computed:
        ax_m.plot(
            path[:2, 1] / 1000, path[:2, 0] / 1000, "-", color="C4", lw=2,
            label="deployment: throw, drift and settling",
        )  # fmt: skip
        path = path[1:]
    ax_m.plot(
        path[:, 1] / 1000, path[:, 0] / 1000, "--", color="C1", label="drift with the wind alone"
    )
    ax_m.plot(
        plan.release_ned[1] / 1000,
        plan.release_ned[0] / 1000,
        "^",
        color="C3",
        ms=9,
        label="release",
    )
    carp = plan.carp_ned
    ax_m.plot(
        carp[1] / 1000,
        carp[0] / 1000,
        "s",
        color="C2",
        mfc="none",
        ms=9,
        label="CARP",
    )
    ax_m.plot(0, 0, "*", color="k", ms=13, label="target")
    ax_m.annotate(
        "N",
        xy=(0.06, 0.93),
        xytext=(0.06, 0.80),
        xycoords="axes fraction",
        arrowprops={"arrowstyle": "->"},
        ha="center",
    )
    ax_m.set_aspect("equal", adjustable="datalim")
    ax_m.set_xlabel("east of the target (km)")
    ax_m.set_ylabel("north of the target (km)")
    ax_m.set_title(
        ("reachable" if plan.reachable else "OUT OF REACH")
        + f", margin {plan.margin / 1000:.2f} km"
    )
    # below the map, where it hides none of it
    ax_m.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    t = plan.table
    speed, direction = to_meteorological(t.wind)
    ax_w.plot(speed, t.altitude / 1000, label="wind speed (m/s)")
    ax_w.plot(t.u, t.altitude / 1000, label="canopy airspeed u (m/s)")
    for bottom, top in plan.no_penetration:
        ax_w.axhspan(bottom / 1000, top / 1000, color="C3", alpha=0.15, label="no penetration")
    ax_d = ax_w.twiny()
    ax_d.plot(direction, t.altitude / 1000, ":", color="C2", label="direction from (deg)")
    ax_d.set_xlim(0, 360)
    ax_d.set_xlabel("wind direction, from (deg)")
    ax_w.set_xlabel("speed (m/s)")
    ax_w.set_ylabel("altitude (km MSL)")
    lines = ax_w.get_legend_handles_labels()
    extra = ax_d.get_legend_handles_labels()
    ax_w.legend(lines[0] + extra[0], lines[1] + extra[1], fontsize=8, loc="lower right")
    for a in (ax_m, ax_w):
        a.grid(True, alpha=0.3)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
