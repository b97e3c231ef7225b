"""Measured canopy data as an AeroModel (aero/table.py), used by glide, trim and dynamics."""

from __future__ import annotations

import numpy as np
import pytest

from ramair.aero.parachute import ParachuteAero
from ramair.aero.table import CanopyTable, TableAero, system_aero
from ramair.dynamics.equilibrium import trimmed_state
from ramair.dynamics.model import DynamicsModel
from ramair.errors import InputError
from ramair.steady.glide import glide
from ramair.steady.trim import brake_sweep, trim
from ramair.system import load_system
from tests.conftest import example


def tabulate(system, path):
    """Sample the analytical canopy on a grid and write it as a table file."""
    aero = ParachuteAero.from_system(system)
    a = np.radians(np.arange(-10.0, 40.01, 0.25))
    d = np.radians(np.arange(0.0, 90.01, 2.5))
    c = aero.coefficients(a[:, None], d[None, :])
    CanopyTable(alpha=a, brake=d, CL=c.canopy.CL, CD=c.canopy.CD, Cm=c.canopy.Cm).write_csv(path)


def test_a_table_of_the_analytical_canopy_reproduces_it(tmp_path, standard):
    tabulate(standard, tmp_path / "wing.csv")
    text = example("standard-300m2").read_text().replace("cm0 = -0.10\n", 'table = "wing.csv"\n')
    (tmp_path / "sys.toml").write_text(text)
    tabled = load_system(tmp_path / "sys.toml")
    assert isinstance(system_aero(tabled), TableAero)
    # glide and trim through the table agree with the equations to interpolation accuracy
    a, b = glide(standard, CL=0.5, altitude=400), glide(tabled, CL=0.5, altitude=400)
    assert b.V == pytest.approx(a.V, rel=1e-4) and b.L_D == pytest.approx(a.L_D, rel=1e-4)
    for brake in np.radians([0.0, 45.0, 90.0]):
        t0, t1 = trim(standard, brake, 400), trim(tabled, brake, 400)
        assert t1.alpha == pytest.approx(t0.alpha, abs=np.radians(0.02))
        assert t1.L_D == pytest.approx(t0.L_D, rel=1e-3)
    assert all(t is not None for t in brake_sweep(tabled, np.radians([0, 30, 60, 90])).trims)
    # the drag breakdown of a tabled system is by part
    from ramair.steady.design import drag_breakdown

    parts = drag_breakdown(tabled).contributions
    assert set(parts) == {"canopy", "lines", "store"}
    assert sum(parts.values()) == pytest.approx(drag_breakdown(standard).CD, rel=1e-4)
    # and the 6-DOF starts from the same equilibrium
    x0, _ = trimmed_state(DynamicsModel.from_system(standard, 400), 0.0, 400)
    x1, _ = trimmed_state(DynamicsModel.from_system(tabled, 400), 0.0, 400)
    np.testing.assert_allclose(x1[6:9], x0[6:9], rtol=1e-3, atol=1e-3)


def test_stall_is_where_the_table_peaks(tmp_path):
    a = np.radians(np.arange(-5.0, 30.1, 1.0))
    cl = np.minimum(3.0 * (a + np.radians(7)), 0.9 - 2.0 * (a - np.radians(10)))
    t = CanopyTable(
        alpha=a,
        brake=np.array([0.0]),
        CL=cl[:, None],
        CD=0.1 + 0 * cl[:, None],
        Cm=-0.1 + 0 * cl[:, None],
    )
    model = TableAero(t, ParachuteAero.from_system(load_system(example("standard-300m2"))))
    assert np.degrees(float(model.stall_angle())) == pytest.approx(10.0, abs=1.0)


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("alpha_deg,CL,CD\n0,0.5,0.1\n", "missing Cm"),
        ("alpha_deg,CL,CD,Cm\n0,0.5,x,0.1\n1,0.5,0.1,0.1\n", "line 2"),
        (
            "alpha_deg,brake_deg,CL,CD,Cm\n0,0,0.5,0.1,0\n1,0,0.6,0.1,0\n0,10,0.6,0.2,0\n",
            "rectangular",
        ),
    ],
)
def test_bad_tables(tmp_path, text, words):
    path = tmp_path / "t.csv"
    path.write_text(text)
    with pytest.raises(InputError, match=words):
        CanopyTable.read_csv(path)


def test_the_aero_model_is_built_once_and_again_when_its_table_changes(tmp_path, standard):
    """system_aero is cached per system; a table edited on disk is read afresh."""
    import os

    path = tmp_path / "wing.csv"
    tabulate(standard, path)
    text = example("standard-300m2").read_text().replace("cm0 = -0.10\n", 'table = "wing.csv"\n')
    (tmp_path / "sys.toml").write_text(text)
    tabled = load_system(tmp_path / "sys.toml")
    first = system_aero(tabled)
    assert system_aero(tabled) is first and system_aero(standard) is system_aero(standard)
    table = CanopyTable.read_csv(path)
    CanopyTable(table.alpha, table.brake, table.CL, 2.0 * table.CD, table.Cm).write_csv(path)
    stat = path.stat()
    os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000))  # a later edit
    again = system_aero(tabled)
    assert again is not first
    c0, c1 = first.coefficients(0.1), again.coefficients(0.1)
    assert c1.canopy.CD == pytest.approx(2.0 * c0.canopy.CD, rel=1e-9)


def test_a_cached_table_cannot_be_changed_by_a_caller(tmp_path, standard):
    """The table behind system_aero's cache is shared by every analysis: its arrays are
    read-only copies of what it was made from."""
    path = tmp_path / "wing.csv"
    tabulate(standard, path)
    table = CanopyTable.read_csv(path)
    for name in ("alpha", "brake", "CL", "CD", "Cm"):
        with pytest.raises(ValueError, match="read-only"):
            getattr(table, name)[0] = 0.0
    cd = table.CD.copy()
    made = CanopyTable(table.alpha, table.brake, table.CL, cd, table.Cm)
    cd[0, 0] = 5.0  # the caller's own array stays the caller's
    assert made.CD[0, 0] == table.CD[0, 0]


def test_the_analyses_take_an_aero_model(standard):
    """trim, brake_sweep, steady_turn and the dynamics fly the AeroModel they are given: the
    system's own by default; another rigging's model gives that rigging's trim."""
    from ramair.aero.table import with_rigging
    from ramair.steady.turn import steady_turn

    own = system_aero(standard)
    assert trim(standard, 0.0, 400.0, aero=own) == trim(standard, 0.0, 400.0)
    mu = standard.rigging.angle + np.radians(2.0)
    other = with_rigging(own, mu)
    assert trim(standard, 0.0, 400.0, aero=other).alpha != trim(standard, 0.0, 400.0).alpha
    swept = brake_sweep(standard, np.radians([0.0, 45.0]), 400.0, aero=other)
    assert swept.trims[0].CL == pytest.approx(trim(standard, 0.0, 400.0, aero=other).CL)
    a, b = (
        steady_turn(standard, np.radians(20.0)),
        steady_turn(standard, np.radians(20.0), aero=own),
    )
    assert a.turn_rate == b.turn_rate
    m = DynamicsModel.from_system(standard, 400.0, aero=other)
    _, t = trimmed_state(m, 0.0, 400.0)
    assert t.alpha == pytest.approx(trim(standard, 0.0, 400.0, aero=other).alpha)


def test_the_sweeps_honour_a_measured_canopy(tmp_path, standard):
    """The area sweep keeps the measured canopy's coefficients at every area (lines scale
    with area as eq (6) says); the A × R/b sweep, which would change the canopy itself, is
    refused naming the table."""
    from ramair.steady.design import sweep_area, sweep_aspect_length

    tabulate(standard, tmp_path / "wing.csv")
    text = example("standard-300m2").read_text().replace("cm0 = -0.10\n", 'table = "wing.csv"\n')
    (tmp_path / "sys.toml").write_text(text)
    tabled = load_system(tmp_path / "sys.toml")
    areas = np.array([100.0, 300.0, 600.0])
    table, analytic = sweep_area(tabled, areas), sweep_area(standard, areas)
    # the table is the analytical canopy sampled: both sweeps agree to interpolation accuracy
    assert table.L_D == pytest.approx(analytic.L_D, rel=1e-3)
    # an edited table (20 % more canopy drag) lowers L/D at every area
    t = CanopyTable.read_csv(tmp_path / "wing.csv")
    CanopyTable(t.alpha, t.brake, t.CL, 1.2 * t.CD, t.Cm).write_csv(tmp_path / "wing.csv")
    draggy = sweep_area(load_system(tmp_path / "sys.toml"), areas)
    assert np.all(draggy.L_D < 0.95 * table.L_D)
    with pytest.raises(InputError, match=r"canopy.table.*A × R/b sweep"):
        sweep_aspect_length(tabled, np.array([2.0, 3.0]), np.array([0.6, 0.8]))
    with pytest.raises(InputError, match="inlet it was measured with"):
        sweep_area(tabled, areas, inlet_height=0.2)
