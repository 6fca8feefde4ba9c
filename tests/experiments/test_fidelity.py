"""`sos-mj fidelity`: the report a person reads, and the JSON contract checks read."""

import json

import pytest

from sos_mj import cli, provenance
from sos_mj.experiments import fidelity
from sos_mj.sim.world import World, touching, wheel_collision_geoms


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    out = tmp_path_factory.mktemp("fidelity")
    assert cli.main(["fidelity", "--out", str(out)]) == 0
    return out, json.loads((out / "fidelity.json").read_text())


def test_the_json_has_the_contract_keys_with_measured_values(report):
    _, doc = report
    assert doc["code_version"] == provenance.code_version()
    assert doc["library_versions"] == provenance.library_versions()
    assert [row["ct"] for row in doc["mud"]] == [0.2, 0.3, 0.5, 0.8, 1.0]
    for row in doc["mud"]:
        assert {"ct", "speed_ratio", "yaw_rate_ratio", "contact_duty", "z_std_mm"} <= set(row)
        assert row["speed_ratio"] == pytest.approx(row["ct"], rel=0.05)
        assert row["yaw_rate_ratio"] == pytest.approx(row["ct"], rel=0.15)
        assert row["contact_duty"] >= 0.95 and row["z_std_mm"] <= 0.3
    ratios = doc["timestep"]["mud_speed_ratio"]
    assert set(ratios) == {"0.002", "0.001", "0.0005"}
    assert max(ratios.values()) - min(ratios.values()) <= 0.03
    particles = doc["particles"]
    assert {"timestep", "floor_cm_10s", "mud_cm_10s", "sim_speed_vs_world"} <= set(particles)
    assert particles["floor_cm_10s"] < 5 and particles["mud_cm_10s"] < 5
    assert particles["sim_speed_vs_world"] > 1  # a particle is cheaper than the world


def test_the_calibrated_numbers_are_what_sysid_fits_and_its_reports_are_kept(report):
    out, doc = report
    for row in doc["calibration"]["mud_k"]:
        assert row["k"] == pytest.approx(row["table_k"], rel=0.01)
        assert (out / "sysid" / f"mud_ct_{row['ct']:g}" / "report.html").is_file()
    arm = doc["calibration"]["particle_armature"]
    assert arm["used"] == pytest.approx(arm["fitted"], rel=0.15)
    assert (out / "sysid" / "particle_armature" / "report.html").is_file()


def test_the_markdown_shows_every_plot_it_wrote(report):
    out, _ = report
    text = (out / "fidelity.md").read_text()
    for png in ("mud_ratios.png", "timestep.png", "particles.png", "crazyflie_step.png"):
        assert (out / png).stat().st_size > 1000
        assert f"]({png})" in text


def test_an_output_that_is_a_file_is_a_usage_error(tmp_path, capsys):
    target = tmp_path / "taken"
    target.write_text("x")
    assert cli.main(["fidelity", "--out", str(target)]) == 2
    assert capsys.readouterr().err.startswith("error: ")


def test_the_contact_watch_finds_the_pairs_a_loop_over_the_contacts_finds():
    """The hold's array test (``sim.world.touching``) against the plain loop over MjContact
    structs, on a robot that has driven onto the mud patch (the wheels touch it)."""
    world = World(fidelity.mud_field(0.5), with_uav=False)
    for _ in range(10):
        world.command_ugv(0.5, 0.3)
        world.step()
    model, data = world.model, world.data
    wheels = wheel_collision_geoms(model)
    pairs = {(int(c.geom1), int(c.geom2)) for c in data.contact[: data.ncon]}
    for other in (model.geom("mud_field").id, model.geom("floor").id):
        loop = [(other, g) in pairs or (g, other) in pairs for g in wheels]
        assert touching(data, wheels, other).tolist() == loop
    assert all(touching(data, wheels, model.geom("mud_field").id))
