"""Monte Carlo studies (`ramair.mission.montecarlo`, `dispersion`): a sample is a pure
function of (root seed, index) — rerun alone it equals its row; a study interrupted and
resumed equals one run straight through, no sample lost or repeated; another study's file
is refused; the accuracy's figures are the definitions'."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ramair.errors import InputError
from ramair.mission import load_mission
from ramair.mission import montecarlo as mc
from ramair.mission.dispersion import Dispersion, draw

MISSION = (
    Path(__file__).resolve().parents[2] / "examples" / "missions" / "small-guided-light-wind.toml"
)


@pytest.fixture(scope="module")
def study():
    return mc.Study.of(load_mission(MISSION), seed=42)


def test_a_draw_is_its_seed_and_index():
    d = Dispersion()
    a, b = draw(d, 5, 7), draw(d, 5, 7)
    assert a.row() == b.row()
    assert np.array_equal(a.wind_generator.standard_normal(4), b.wind_generator.standard_normal(4))
    assert draw(d, 5, 8).row() != a.row()
    assert draw(d, 6, 7).row() != a.row()
    none = draw(Dispersion(release=0.0, mass=0.0, rigging=0.0, lift=0.0, drag=0.0), 5, 7)
    assert (none.release_north, none.mass_factor, none.lift_factor) == (0.0, 1.0, 1.0)


def test_a_sample_rerun_alone_equals_its_row(study):
    rows = study.fly([3, 7, 9])
    alone = study.fly([7])[0]
    assert rows[1] == alone
    assert all(r["status"] == "landed" for r in rows)
    assert len({r["miss_m"] for r in rows}) == 3  # each its own drop


def test_a_resumed_study_equals_one_run(study, tmp_path, monkeypatch):
    monkeypatch.setattr(mc, "CHUNK", 2)
    straight = mc.run(study, 5, tmp_path / "a.csv")
    path = tmp_path / "b.csv"
    mc.run(study, 3, path)  # interrupted after three
    with path.open("a", encoding="utf-8") as f:
        f.write("4,12.5,")  # and in the middle of writing a row
    resumed = mc.run(study, 5, path)
    assert resumed == straight
    indices = [
        int(line.split(",")[0]) for line in path.read_text().splitlines()[len(study.header()) + 1 :]
    ]
    assert sorted(indices) == list(range(5))  # none lost, none twice
    # a study already complete flies nothing more
    assert mc.run(study, 5, path) == straight


def test_another_studys_file_is_refused(study, tmp_path):
    path = tmp_path / "s.csv"
    mc.run(study, 1, path)
    other = mc.Study(study.mission, study.release, study.dispersion, seed=43)
    with pytest.raises(InputError, match="another study"):
        mc.run(other, 1, path)


def _rows(misses, north=None, wind=3.0, heading=0.0):
    rows = []
    for k, m in enumerate(misses):
        rows.append(
            {
                "index": k,
                "status": "landed" if math.isfinite(m) else "tumbling",
                "miss_m": m,
                "north_m": m if north is None else north[k],
                "east_m": 0.0,
                "touchdown_w": 2.0,
                "touchdown_u": 4.0,
                "touchdown_air_u": 6.0,
                "heading_deg": 0.0,
                "heading_to_wind_deg": heading,
                "surface_wind_m_s": wind,
                "time_s": 700.0,
                "spiral_longest_s": 12.0 if k == 0 else 2.0,
            }
        )
    return rows


def test_the_accuracy_is_the_definitions():
    """CEP50/90: the miss distance's 50th and 90th percentiles about the target (a drop
    that did not land counts beyond every circle); bootstrap 95 % intervals about them;
    the fraction within 100 m; the mean point of impact's offset."""
    misses = np.arange(1.0, 101.0) * 2.0  # 2, 4, …, 200 m
    acc = mc.Accuracy.of(_rows(misses))
    assert acc.cep50 == 100.0 and acc.cep90 == 180.0
    assert acc.cep50_interval[0] < 100.0 < acc.cep50_interval[1]
    assert acc.cep90_interval[0] < 180.0 < acc.cep90_interval[1]
    assert acc.within_100m == 0.5
    assert acc.mpi_north == pytest.approx(101.0) and acc.mpi_east == 0.0
    assert acc.into_wind == 1.0
    assert acc.spiral_exceedances == 1  # the first, 12 s in one spell
    again = mc.Accuracy.of(_rows(misses))
    assert again == acc  # the bootstrap is seeded
    # drops that did not land are a result: beyond every circle, so a CEP whose share
    # they hold is None (no radius holds it), and so is an interval's bound among them
    lost = mc.Accuracy.of(_rows([10.0, 20.0, math.inf, math.inf]))
    assert lost.landed == 2 and lost.within_100m == 0.5
    assert lost.cep50 == 20.0 and lost.cep90 is None
    assert lost.cep90_interval[1] is None  # its upper bound among the lost drops
    most = mc.Accuracy.of(_rows([10.0, math.inf, math.inf]))
    assert most.cep50 is None and most.cep50_interval[1] is None
    none = mc.Accuracy.of(_rows([math.inf]))
    assert none.landed == 0 and none.mpi_north is None and none.touchdown_w is None
    assert none.to_dict()["mpi_offset_m"] is None
    crosswind = mc.Accuracy.of(_rows([5.0, 5.0], heading=60.0))
    assert crosswind.into_wind == 0.0
    calm = mc.Accuracy.of(_rows([5.0], wind=1.0))
    assert calm.into_wind is None  # calm air: not applicable


@pytest.mark.parametrize(
    ("table", "field"),
    [
        ({"release_sigma_m": -1.0}, "dispersion.release_sigma_m"),
        ({"turbulence": "stormy"}, "dispersion.turbulence"),
        ({"mass_sigma_fraction": "x"}, "dispersion.mass_sigma_fraction"),
        ({"gusts": 1.0}, "dispersion.gusts"),
    ],
)
def test_bad_dispersions_are_refused_by_name(table, field):
    with pytest.raises(InputError, match=field):
        Dispersion.from_table(table)


def test_the_dispersion_table_reads_its_units():
    d = Dispersion.from_table({"rigging_sigma_deg": 1.0, "turbulence": "none"})
    assert d.rigging == pytest.approx(math.radians(1.0)) and d.turbulence == "none"
    assert d.to_dict()["rigging_sigma_deg"] == pytest.approx(1.0)


def test_ramair_montecarlo_writes_resumes_and_refuses(tmp_path):
    """`ramair montecarlo`: the JSON keys; the rows, landings and plot written; a larger
    -n extends the same file (the first rows kept as they were); another seed's study is
    refused with one line, exit 2."""
    import json

    from tests.conftest import run_cli

    out = tmp_path / "out"
    args = ["montecarlo", str(MISSION), "-n", "3", "--seed", "5", "--out", str(out), "--json"]
    first = run_cli(*args)
    assert first.exit_code == 0, first.output
    data = json.loads(first.stdout)
    for key in ("n", "seed", "cep50_m", "cep90_m", "within_100m", "touchdown_w_mean",
                "touchdown_u_mean", "mpi_offset_m"):  # fmt: skip
        assert key in data
    assert data["n"] == 3 and data["seed"] == 5
    rows_file = out / "small-guided-light-wind-montecarlo.csv"
    before = rows_file.read_text().splitlines()
    assert len(before) == 5 + 1 + 3  # the header lines, the columns, three rows
    assert before[3] == "# plant = 6dof" and data["plant"] == "6dof"
    for name in (
        "small-guided-light-wind-landings.geojson",
        "small-guided-light-wind-montecarlo.png",
    ):
        assert (out / name).stat().st_size > 0
    landings = json.loads((out / "small-guided-light-wind-landings.geojson").read_text())
    assert len(landings["features"]) == 1 + 3
    more = run_cli(*[a if a != "3" else "5" for a in args])
    assert more.exit_code == 0, more.output
    after = rows_file.read_text().splitlines()
    assert after[: len(before)] == before and len(after) == len(before) + 2
    other = run_cli("montecarlo", str(MISSION), "-n", "3", "--seed", "6", "--out", str(out))
    assert other.exit_code == 2
    assert "another study" in other.output and "Traceback" not in other.output
    # another plant: its own files beside the mission's model's, which stay as they were
    reduced = run_cli(*args[:-1], "--plant", "reduced", "--json")
    assert reduced.exit_code == 0, reduced.output
    assert json.loads(reduced.stdout)["plant"] == "reduced"
    own = (out / "small-guided-light-wind-reduced-montecarlo.csv").read_text().splitlines()
    assert own[3] == "# plant = reduced" and len(own) == 5 + 1 + 3
    assert (out / "small-guided-light-wind-reduced-montecarlo.png").stat().st_size > 0
    assert rows_file.read_text().splitlines() == after
    bad = run_cli(*args[:-1], "--plant", "rigid")
    assert bad.exit_code == 2 and "--plant" in bad.output and "Traceback" not in bad.output


CALM = MISSION.parent / "standard-35000ft-20km.toml"


@pytest.mark.parametrize("seed", [3, 4])
def test_a_calm_air_study_is_a_result_with_into_the_wind_not_applicable(tmp_path, seed):
    """The shipped calm mission with -n 1 (it failed for 16 of 24 seeds: "non-finite
    into_wind (nan)", exit 1, files left behind): a result, "into the wind" null in the
    JSON, not applicable in the table, which says why; the navigation flown is named."""
    import json

    from tests.conftest import run_cli

    args = ("montecarlo", CALM, "-n", "1", "--seed", seed, "--plant", "reduced")
    result = run_cli(*args, "--out", tmp_path / "j", "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["into_wind"] is None and data["landed"] == 1
    assert data["navigation"] == "gps"
    table = run_cli(*args, "--out", tmp_path / "t")
    assert table.exit_code == 0, table.output
    assert "into the wind: not applicable" in table.output
    assert "GNSS navigation" in table.output


def test_drops_that_do_not_land_are_counted_and_shown(tmp_path, monkeypatch):
    """A study where some drops do not land (their time cut short): exit 0, the count in
    the JSON and the table's note, CEPs null where their share did not land, the plot and
    the landings written."""
    import json

    from ramair.mission import flight
    from tests.conftest import run_cli

    real = flight.released

    def short(mission, dt=0.02):  # time for some drops, not all
        r = real(mission, dt)
        return flight.Release(
            r.plan, r.model, r.state, r.gp, r.profile, r.top, r.dt, 0.0 * r.duration + 1.0
        )

    monkeypatch.setattr(flight, "released", short)
    out = tmp_path / "out"
    result = run_cli("montecarlo", MISSION, "-n", "3", "--out", out, "--json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["landed"] == 0 and data["n"] == 3
    assert data["cep50_m"] is None and data["into_wind"] is None
    assert (out / "small-guided-light-wind-landings.geojson").is_file()
    assert (out / "small-guided-light-wind-montecarlo.png").is_file()
    table = run_cli("montecarlo", MISSION, "-n", "3", "--out", out)
    assert "3 of 3 drops did not land" in table.output


def test_a_failed_study_leaves_no_landings_or_plot(tmp_path, monkeypatch):
    """A study whose result cannot be made writes neither its landings nor its plot."""
    from ramair.errors import AnalysisError
    from tests.conftest import run_cli

    def fails(rows):
        raise AnalysisError("the accuracy could not be made")

    monkeypatch.setattr(mc.Accuracy, "of", staticmethod(fails))
    out = tmp_path / "out"
    result = run_cli("montecarlo", MISSION, "-n", "2", "--out", out)
    assert result.exit_code == 1
    assert "could not be made" in result.output
    left = sorted(p.name for p in out.iterdir()) if out.exists() else []
    assert left == ["small-guided-light-wind-montecarlo.csv"]  # the resumable rows alone


def test_each_dispersion_is_its_own_draw_of_its_own_sigma():
    """Over 4,000 draws each factor's spread is its own σ (to 5 %), and the six are
    independent (|correlation| < 0.06): a mutant that swaps the lift and drag σ, ties two
    to one normal number, or drops a factor's σ, fails here (it passed all the Monte Carlo
    tests before). The draws are clipped at CLIP_SIGMA σ, which leaves σ within 0.1 %."""
    from ramair.mission.dispersion import CLIP_SIGMA

    d = Dispersion(release=50.0, mass=0.02, rigging=0.01, lift=0.03, drag=0.05)
    draws = [draw(d, 11, k) for k in range(4000)]
    columns = np.array(
        [
            [s.release_north, s.release_east, s.mass_factor - 1.0, s.rigging_change,
             s.lift_factor - 1.0, s.drag_factor - 1.0]
            for s in draws
        ]
    )  # fmt: skip
    sigmas = np.array([50.0, 50.0, 0.02, 0.01, 0.03, 0.05])
    assert np.std(columns, axis=0) == pytest.approx(sigmas, rel=0.05)
    assert np.abs(np.mean(columns, axis=0) / sigmas).max() < 0.06
    corr = np.corrcoef(columns.T)
    assert np.max(np.abs(corr - np.eye(6))) < 0.06
    assert np.max(np.abs(columns) / sigmas) <= CLIP_SIGMA + 1e-12
    # the seeds of the turbulence and the navigation are each drop's own, and differ
    assert len({s.turbulence_seed for s in draws}) == len(draws)
    assert all(s.turbulence_seed != s.navigation_seed for s in draws)


def test_a_draw_is_the_documented_stream():
    """Sample k of root seed s, computed here from the scheme the study's file promises
    (numpy's SeedSequence([s, k]) spawned in two — the scalars' stream and the wind's —;
    six standard normals, clipped at CLIP_SIGMA, scaled by each σ about its factor of 1;
    then two seeds below 2^52): any drift in the order, the signs, the count of numbers or
    the seeds' range would change every study's samples, and resumed studies would mix
    two streams."""
    from ramair.mission.dispersion import CLIP_SIGMA

    d = Dispersion(release=50.0, mass=0.02, rigging=0.01, lift=0.03, drag=0.05)
    sigmas = (d.release, d.release, d.mass, d.rigging, d.lift, d.drag)
    for seed, k in ((0, 0), (3, 17), (2**40, 5)):
        scalars, wind = np.random.SeedSequence([seed, k]).spawn(2)
        g = np.random.default_rng(scalars)
        z = np.clip(g.standard_normal(6), -CLIP_SIGMA, CLIP_SIGMA)
        seeds = g.integers(0, 2**52, size=2)
        s = draw(d, seed, k)
        got = (s.release_north, s.release_east, s.mass_factor - 1.0, s.rigging_change,
               s.lift_factor - 1.0, s.drag_factor - 1.0)  # fmt: skip
        assert got == pytest.approx(tuple(sig * zk for sig, zk in zip(sigmas, z, strict=True)))
        assert (s.turbulence_seed, s.navigation_seed) == (int(seeds[0]), int(seeds[1]))
        expected_wind = np.random.default_rng(wind).standard_normal(3)
        assert np.array_equal(s.wind_generator.standard_normal(3), expected_wind)


@pytest.mark.parametrize("seed, index", [(-1, 0), (0, -1), (1.5, 0), (0, 2.5)])
def test_a_draw_of_a_negative_or_fractional_seed_or_index_is_refused(seed, index):
    """Seeds and indices are whole numbers ≥ 0; 0 is one (the first sample, the default
    seed)."""
    with pytest.raises(InputError, match="seed" if seed != 0 else "index"):
        draw(Dispersion(), seed, index)
    assert draw(Dispersion(), 0, 0).index == 0
