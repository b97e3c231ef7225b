"""Airfoil coordinates: Selig/Lednicer `.dat` files, the shipped sections, NACA 4-digit
generation, thickness scaling and the ram-air inlet cut (§2.1, §3.2, §4.5).

Coordinates are in chords with the leading edge at (0, 0) and the trailing edge at (1, 0),
ordered as Selig's format: trailing edge → upper surface → leading edge → lower surface →
trailing edge (clockwise about the section).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.optimize import brentq

from ramair.errors import InputError
from ramair.files import read_text

#: Shipped sections: name → (file, description). Aliases map to these names.
BUILTIN = {
    "clarky": ("clarky.dat", "Clark Y, 11.7 % thick (UIUC database)"),
    "ls417": ("ls417.dat", "NASA LS(1)-0417 (GA(W)-1), 17 % thick (UIUC database)"),
}
ALIASES = {
    "clark-y": "clarky",
    "clark_y": "clarky",
    "ls1-0417": "ls417",
    "ls(1)-0417": "ls417",
    "ls10417": "ls417",
    "gaw1": "ls417",
    "ga(w)-1": "ls417",
}


@dataclass(frozen=True, eq=False)
class Airfoil:
    """A closed section outline in chords, Selig order (x, y arrays of equal length)."""

    name: str
    x: np.ndarray
    y: np.ndarray

    @property
    def points(self) -> np.ndarray:
        """(n, 2) array of the outline."""
        return np.column_stack([self.x, self.y])

    def surfaces(self) -> tuple[np.ndarray, np.ndarray]:
        """Upper and lower surfaces, each as (n, 2) from the leading edge to the trailing edge."""
        i = int(np.argmin(self.x))
        upper = self.points[: i + 1][::-1]
        lower = self.points[i:]
        return upper, lower

    def thickness_and_camber(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Thickness and camber (chords) at stations `x`, from the surfaces interpolated in x."""
        upper, lower = self.surfaces()
        yu = np.interp(x, upper[:, 0], upper[:, 1])
        yl = np.interp(x, lower[:, 0], lower[:, 1])
        return yu - yl, 0.5 * (yu + yl)

    @property
    def max_thickness(self) -> float:
        """Largest thickness, chords."""
        t, _ = self.thickness_and_camber(np.linspace(0.0, 1.0, 2001))
        return float(np.max(t))

    def contour(self) -> Contour:
        """The outline as a smooth curve parametrised by arc length."""
        return Contour.through(self.points)


@dataclass(frozen=True, eq=False)
class Contour:
    """A closed section outline as a cubic spline in arc length s (from the upper TE point).

    The trailing edge is a corner, so the spline is not periodic: s = 0 is the trailing edge
    on the upper surface, s = length the trailing edge on the lower surface.
    """

    length: float
    s_leading_edge: float
    _x: CubicSpline
    _y: CubicSpline

    @classmethod
    def through(cls, points: np.ndarray) -> Contour:
        """The spline through outline points in Selig order."""
        d = np.hypot(*np.diff(points, axis=0).T)
        keep = np.concatenate([[True], d > 1e-12])  # drop repeated points
        points = points[keep]
        s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
        i = int(np.argmin(points[:, 0]))
        return cls(
            length=float(s[-1]),
            s_leading_edge=float(s[i]),
            _x=CubicSpline(s, points[:, 0]),
            _y=CubicSpline(s, points[:, 1]),
        )

    def __call__(self, s: np.ndarray) -> np.ndarray:
        """Points (…, 2) at arc lengths `s`."""
        s = np.asarray(s, dtype=float)
        return np.stack([self._x(s), self._y(s)], axis=-1)

    def tangent(self, s: np.ndarray) -> np.ndarray:
        """Unit tangents (…, 2) in the direction of increasing s."""
        t = np.stack([self._x(s, 1), self._y(s, 1)], axis=-1)
        return t / np.linalg.norm(t, axis=-1, keepdims=True)


def _normalise(name: str, pts: np.ndarray) -> Airfoil:
    """Scale and rotate so the leading edge is (0, 0) and the trailing edge (1, 0).

    Coordinates already in chords (leading edge at the origin, trailing edge at x = 1) are
    kept as they are, since their chord line is the section's own; otherwise the leading
    edge is taken as the point farthest from the trailing edge.
    """
    te = 0.5 * (pts[0] + pts[-1])
    i_min = int(np.argmin(pts[:, 0]))
    if np.allclose(pts[i_min], 0.0, atol=1e-6) and np.allclose(te, [1.0, 0.0], atol=5e-3):
        return Airfoil(name=name, x=pts[:, 0].copy(), y=pts[:, 1].copy())
    le = pts[int(np.argmax(np.hypot(*(pts - te).T)))]  # the point farthest from the TE
    chord = te - le
    c = float(np.hypot(*chord))
    cos, sin = chord / c
    rel = pts - le
    x = (rel[:, 0] * cos + rel[:, 1] * sin) / c
    y = (-rel[:, 0] * sin + rel[:, 1] * cos) / c
    return Airfoil(name=name, x=x, y=y)


#: Largest coordinate a `.dat` file may give (chords, or millimetres of a drawing).
MAX_COORDINATE = 1e6


def parse_dat(text: str, source: str = "airfoil") -> Airfoil:
    """An airfoil from the text of a Selig- or Lednicer-format `.dat` file."""
    lines = [ln.strip() for ln in text.splitlines()]
    name = ""
    rows: list[tuple[float, float]] = []
    number = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eEdD][-+]?\d+)?$")
    for k, line in enumerate(lines, start=1):
        if not line:
            continue
        parts = line.replace(",", " ").split()
        if len(parts) == 2 and all(number.match(p) for p in parts):
            rows.append(
                (
                    float(parts[0].replace("d", "e").replace("D", "e")),
                    float(parts[1].replace("d", "e").replace("D", "e")),
                )
            )
        elif not rows and not name:
            name = line
        else:
            raise InputError(source, line[:40], f"line {k}: expected two numbers 'x y'")
    if len(rows) < 5:
        raise InputError(source, len(rows), "needs at least 5 coordinate pairs")
    pts = np.array(rows)
    counts = pts[0]
    if np.all(counts > 1.5) and np.all(counts == np.round(counts)) and counts.sum() == len(pts) - 1:
        # Lednicer: the point counts, then the upper and lower surfaces, leading edge → TE
        n_up, n_lo = int(pts[0, 0]), int(pts[0, 1])
        body = pts[1:]
        if n_up + n_lo != len(body):
            raise InputError(
                source,
                f"{n_up} + {n_lo}",
                f"Lednicer counts do not match the {len(body)} points given",
            )
        upper, lower = body[:n_up], body[n_up:]
        pts = np.vstack([upper[::-1], lower[1:] if np.allclose(lower[0], upper[0]) else lower])
    if not np.all(np.isfinite(pts)) or np.any(np.abs(pts) > MAX_COORDINATE):
        raise InputError(
            source, name or source, f"coordinates must be finite numbers within ±{MAX_COORDINATE:g}"
        )
    # A point repeated at once (as some exports write the leading edge) adds no panel.
    keep = np.concatenate([[True], np.any(np.abs(np.diff(pts, axis=0)) > 1e-12, axis=1)])
    pts = pts[keep]
    # Shoelace area: positive for Selig order (trailing edge, over the upper surface to the
    # leading edge, back under the lower), negative for the same points listed backwards.
    area = 0.5 * float(
        np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    )
    span = float(np.ptp(pts[:, 0])) or 1.0
    if abs(area) < 1e-4 * span**2:
        raise InputError(source, name or source, "the points enclose no area (not a section)")
    if area < 0:
        pts = pts[::-1]
    airfoil = _normalise(name or source, pts)
    upper, lower = airfoil.surfaces()
    if (
        len(upper) < 3
        or len(lower) < 3
        or np.any(np.diff(upper[:, 0]) < -1e-9)
        or np.any(np.diff(lower[:, 0]) < -1e-9)
    ):
        raise InputError(
            source,
            name or source,
            "points must run trailing edge → upper surface → leading edge → "
            "lower surface → trailing edge (Selig order)",
        )
    thickness, _ = airfoil.thickness_and_camber(np.linspace(0.0, 1.0, 201))
    if np.min(thickness) < -1e-3:
        raise InputError(
            source, name or source, "the upper and lower surfaces cross (the outline is twisted)"
        )
    return airfoil


def read_dat(path: str | Path) -> Airfoil:
    """An airfoil from a Selig- or Lednicer-format `.dat` file."""
    return parse_dat(read_text(path, "airfoil"), source=str(path))


def naca4(code: str, n_points: int = 201) -> Airfoil:
    """NACA 4-digit section `code` (e.g. "4412") with a closed trailing edge.

    Thickness y_t = 5t(0.2969√x − 0.1260x − 0.3516x² + 0.2843x³ − 0.1036x⁴) (the −0.1036
    closes the trailing edge); camber m, position p; points cosine-spaced in x.
    """
    if not re.fullmatch(r"\d{4}", code):
        raise InputError(
            "airfoil", f"naca{code}", "a NACA 4-digit code is four digits, e.g. naca4412"
        )
    m, p, t = int(code[0]) / 100, int(code[1]) / 10, int(code[2:]) / 100
    if t <= 0:
        raise InputError("airfoil", f"naca{code}", "thickness digits must not be 00")
    if m > 0 and not 0 < p < 1:
        raise InputError(
            "airfoil", f"naca{code}", "a cambered section needs its camber position 1–9"
        )
    beta = np.linspace(0.0, np.pi, (n_points + 1) // 2)
    x = 0.5 * (1.0 - np.cos(beta))
    yt = 5 * t * (0.2969 * np.sqrt(x) - 0.1260 * x - 0.3516 * x**2 + 0.2843 * x**3 - 0.1036 * x**4)
    if m > 0:
        fore = x < p
        yc = np.where(
            fore, m / p**2 * (2 * p * x - x**2), m / (1 - p) ** 2 * (1 - 2 * p + 2 * p * x - x**2)
        )
        dyc = np.where(fore, 2 * m / p**2 * (p - x), 2 * m / (1 - p) ** 2 * (p - x))
    else:
        yc = dyc = np.zeros_like(x)
    th = np.arctan(dyc)
    xu, yu = x - yt * np.sin(th), yc + yt * np.cos(th)
    xl, yl = x + yt * np.sin(th), yc - yt * np.cos(th)
    pts = np.vstack([np.column_stack([xu, yu])[::-1], np.column_stack([xl, yl])[1:]])
    return Airfoil(name=f"NACA {code}", x=pts[:, 0], y=pts[:, 1])


def builtin(name: str) -> Airfoil:
    """A shipped section ('clarky', 'ls417') or a NACA 4-digit one ('naca4412')."""
    key = ALIASES.get(name.lower(), name.lower())
    if re.fullmatch(r"naca\s*-?\d{4}", key):
        return naca4(key[-4:])
    if key not in BUILTIN:
        names = ", ".join([*BUILTIN, "naca + 4 digits (e.g. naca4412)"])
        raise InputError("airfoil", name, f"unknown section; known: {names}, or a .dat file path")
    text = resources.files("ramair.aero").joinpath("data", BUILTIN[key][0]).read_text()
    return parse_dat(text, source=key)


def airfoil(name_or_path: str) -> Airfoil:
    """A section by name (see `builtin`) or from a `.dat` file path."""
    if name_or_path.lower().endswith(".dat") or Path(name_or_path).suffix:
        return read_dat(name_or_path)
    return builtin(name_or_path)


def scale_thickness(section: Airfoil, thickness: float, keep_camber: bool = False) -> Airfoil:
    """The section with its maximum thickness set to `thickness` (chords).

    By default every ordinate is scaled (y → k·y), camber with thickness: this is how the
    thick Clark Y sections of ram-air canopies are drawn, keeping the flat lower surface
    (§2.1: "the Clark Y section with a section depth of typically 18 % chord").
    With `keep_camber`, only the thickness about the camber line is scaled.
    """
    if not 0 < thickness <= 0.6:
        raise InputError("thickness", thickness, "must be a fraction of chord in (0, 0.6]")
    k = thickness / section.max_thickness
    label = f"{section.name} at {100 * thickness:.3g} %"
    if not keep_camber:
        return Airfoil(name=label, x=section.x, y=k * section.y)
    _, camber = section.thickness_and_camber(section.x)
    return Airfoil(name=label, x=section.x, y=camber + k * (section.y - camber))


@dataclass(frozen=True)
class InletCut:
    """Where the open nose of a ram-air section is cut: lip arc lengths on the contour.

    s_upper: arc length of the upper lip (from the upper trailing edge); s_lower: of the lower
    lip; height: distance between the lips, chords; angle: the cut line's angle to the
    chord normal, rad (positive: the lower lip lies aft of the upper one).
    """

    s_upper: float
    s_lower: float
    height: float
    angle: float
    upper_lip: tuple[float, float]
    lower_lip: tuple[float, float]


def inlet_cut(contour: Contour, height: float, angle: float = 0.0) -> InletCut:
    """Cut the nose off `contour` by a straight line so the lips lie `height` apart (chords).

    The cut line makes `angle` (rad) with the normal to the chord and is moved aft from the
    leading edge until the lips it meets on the two surfaces are `height` apart.
    """
    if not abs(angle) < np.radians(60.0):
        raise InputError("cut_angle_deg", float(np.degrees(angle)), "must be between -60 and 60")
    if not height > 0:
        raise InputError("inlet", height, "must be a fraction of chord > 0")
    # The cut line runs along d = (−sin a, cos a): for a > 0 it leans forward at the top, so
    # the lower lip lies aft. A point's position across the line is q = x·cos a + y·sin a.
    cos_a, sin_a = np.cos(angle), np.sin(angle)
    s_le = contour.s_leading_edge

    def across(s):
        p = contour(s)
        return p[..., 0] * cos_a + p[..., 1] * sin_a

    s_up = np.linspace(0.0, s_le, 2001)
    s_lo = np.linspace(s_le, contour.length, 2001)
    q_up, q_lo = across(s_up), across(s_lo)
    q_nose = float(across(s_le))

    def lips(q):
        # The lip on each surface: the point nearest the nose where the surface crosses q.
        iu = np.flatnonzero(np.diff(np.sign(q_up - q)))[-1]
        il = np.flatnonzero(np.diff(np.sign(q_lo - q)))[0]
        su = brentq(lambda s: across(s) - q, s_up[iu], s_up[iu + 1])
        sl = brentq(lambda s: across(s) - q, s_lo[il], s_lo[il + 1])
        return su, sl

    def gap(q):
        su, sl = lips(q)
        return float(np.hypot(*(contour(su) - contour(sl))))

    # Nose-first samples of q on each surface, keeping those that set a new maximum so
    # that q → s is single-valued (the spline may dip ahead of the data's leading edge).
    q_u_aft, s_u_aft = q_up[::-1], s_up[::-1]
    prefix_u = np.concatenate([[True], q_u_aft[1:] > np.maximum.accumulate(q_u_aft)[:-1]])
    prefix_l = np.concatenate([[True], q_lo[1:] > np.maximum.accumulate(q_lo)[:-1]])

    def gap_fast(q):
        su = np.interp(q, q_u_aft[prefix_u], s_u_aft[prefix_u])
        sl = np.interp(q, q_lo[prefix_l], s_lo[prefix_l])
        return np.hypot(*(contour(su) - contour(sl)).T)

    top = min(q_u_aft[prefix_u][-1], q_lo[prefix_l][-1])
    qs = np.linspace(q_nose, top, 2001)
    gaps = gap_fast(qs)
    if height >= gaps.max():
        raise InputError(
            "inlet",
            height,
            f"larger than the section allows at this cut angle (at most {gaps.max():.3f} chords)",
        )
    j = int(np.argmax(gaps >= height))
    q = brentq(lambda q: gap(q) - height, qs[max(j - 2, 0)], qs[min(j + 1, qs.size - 1)])
    su, sl = lips(q)
    return InletCut(
        s_upper=float(su),
        s_lower=float(sl),
        height=float(height),
        angle=float(angle),
        upper_lip=tuple(contour(su)),
        lower_lip=tuple(contour(sl)),
    )
