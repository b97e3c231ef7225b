"""Barrows' arched-wing apparent masses against an independent oracle (barrows_oracle.py,
written from Barrows' equations as glidersim and Heatwole's thesis transcribe them)."""

from __future__ import annotations

import numpy as np
import pytest

from ramair.dynamics.apparent_mass import apparent_mass, barrows_apparent_mass, section_geometry
from ramair.system import load_system
from tests.conftest import EXAMPLES
from tests.dynamics import barrows_oracle as oracle


@pytest.mark.parametrize("name", ["small-36m2", "standard-300m2", "turn-300m2"])
def test_barrows_terms_match_the_oracle(name):
    system = load_system(EXAMPLES / f"{name}.toml")
    rho = 1.225
    b, c, R = system.canopy.span, system.canopy.chord, system.line_length
    t = section_geometry(system)[0] * c
    a = R * (1 - np.cos(b / (2 * R)))
    ref = oracle.barrows(rho, b, c, t, a)
    got = barrows_apparent_mass(system, rho)
    for key in ("m11", "m22", "m33", "I11", "I22", "I33"):
        assert getattr(got, key) == pytest.approx(ref[key], rel=1e-9), key
    assert got.roll_centre_depth == pytest.approx(ref["depth_RC"], rel=1e-9)
    assert got.pitch_centre_depth == pytest.approx(ref["depth_PC"], rel=1e-9)
    assert got.matrix == pytest.approx(ref["A_Q"], rel=1e-9, abs=1e-9 * np.abs(ref["A_Q"]).max())
    assert got.matrix == pytest.approx(got.matrix.T)  # symmetric
    assert np.all(np.linalg.eigvalsh(got.matrix) > 0)  # a kinetic energy
    # the sway–roll coupling about the quarter chord: −m22 × the roll centre's depth
    assert got.matrix[1, 3] == pytest.approx(-got.m22 * got.roll_centre_depth, rel=1e-12)
    # Barrows' sideways mass is about twice Lissaman & Brown's on these systems
    assert 1.5 < got.m22 / apparent_mass(system, rho).B < 3.0


def test_lissaman_brown_is_unchanged():
    """Lissaman & Brown's option: the values before Barrows' model was added."""
    system = load_system(EXAMPLES / "small-36m2.toml")
    am = apparent_mass(system, 1.225)
    b, c, R = system.canopy.span, system.canopy.chord, system.line_length
    t = section_geometry(system)[0] * c
    a = R * (1 - np.cos(b / (2 * R)))
    ref = oracle.lissaman_brown(1.225, b, c, t, a)
    for key in ("A", "B", "C"):
        assert getattr(am, key) == pytest.approx(ref[key], rel=1e-12), key


def test_the_lissaman_brown_option_reproduces_the_earlier_flare():
    """The §7.2 flare with apparent_masses = "lissaman-brown" gives what ramair gave before
    Barrows' masses became the default (min w / w0 0.3788, 2.22 s after the pull; the
    reproduction's claims table); Barrows' gives 0.3999 and 2.14 s."""
    import dataclasses

    from ramair.dynamics.history import key_figures
    from ramair.dynamics.scenario import load_scenario, run_scenario

    scenario = load_scenario(EXAMPLES / "scenarios" / "flare-small.toml")
    for model, ratio in (("lissaman-brown", 0.3788), ("barrows", 0.3999)):
        kf = key_figures(run_scenario(dataclasses.replace(scenario, apparent_masses=model)))
        assert kf.min_w / kf.start["w"] == pytest.approx(ratio, abs=0.0005), model
    text = (EXAMPLES / "scenarios" / "flare-small.toml").read_text()
    assert "apparent_masses" not in text  # the default is Barrows'


def test_the_model_carries_the_matrix_it_flies():
    from ramair.dynamics.eom import PA
    from ramair.dynamics.model import DynamicsModel

    system = load_system(EXAMPLES / "small-36m2.toml")
    m = DynamicsModel.from_system(system, 400.0)
    assert m.apparent_masses == "barrows"
    assert m.params[PA.AM : PA.AM + 36] == pytest.approx(m.apparent_matrix.ravel())
    from ramair.environment.atmosphere import density

    expected = barrows_apparent_mass(system, density(400.0)).matrix
    assert m.apparent_matrix == pytest.approx(expected, rel=1e-12)
