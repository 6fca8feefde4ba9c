"""MuJoCo's warnings reach Python's logging, never standard output or the working folder."""

import logging

import mujoco
import numpy as np
import pytest
from mujoco import batch as mjbatch

from sos_mj import cli
from sos_mj.experiments import bench
from sos_mj.sim import mujoco_log, paths

BALL = '<mujoco><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>'


@pytest.fixture
def default_handler():
    """MuJoCo's own warning handler while the test runs; ours again afterwards."""
    mujoco.set_mju_user_warning(None)
    yield
    mujoco_log.route_warnings()


def diverge(model: mujoco.MjModel) -> mujoco.MjData:
    """One step from a non-finite velocity: MuJoCo warns (mjWARN_BADQVEL) and resets."""
    data = mujoco.MjData(model)
    data.qvel[:] = np.nan
    mujoco.mj_step(model, data)
    return data


def test_mujocos_own_handler_writes_a_log_file_in_the_working_folder(
    default_handler, tmp_path, monkeypatch
):
    """What routing prevents: the control for the test below."""
    monkeypatch.chdir(tmp_path)
    data = diverge(mujoco.MjModel.from_xml_string(BALL))
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number == 1
    assert "Nan, Inf or huge value in QVEL" in (tmp_path / "MUJOCO_LOG.TXT").read_text()


def test_a_routed_warning_is_a_log_record_and_nothing_else(
    default_handler, tmp_path, monkeypatch, caplog, capfd
):
    monkeypatch.chdir(tmp_path)
    mujoco_log.route_warnings()
    with caplog.at_level(logging.INFO, logger="sos_mj.sim.mujoco"):
        data = diverge(mujoco.MjModel.from_xml_string(BALL))
    # the warning is still counted, which is what the world and the particles check
    assert data.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number == 1
    (record,) = [r for r in caplog.records if r.name == "sos_mj.sim.mujoco"]
    assert record.levelno == logging.INFO
    assert record.getMessage().startswith("MuJoCo: Nan, Inf or huge value in QVEL at DOF 0")
    assert capfd.readouterr().out == ""
    assert list(tmp_path.iterdir()) == []


def test_warnings_from_the_batchs_threads_are_records_too(default_handler, caplog):
    mujoco_log.route_warnings()
    sims = mjbatch.Batch(mujoco.MjModel.from_xml_string(BALL), 6, 2, persistent=True)
    qvel = sims.bind("qvel")
    qvel[1] = np.nan
    qvel[4] = np.nan
    with caplog.at_level(logging.INFO, logger="sos_mj.sim.mujoco"):
        sims.step()
    texts = [r.getMessage() for r in caplog.records if r.name == "sos_mj.sim.mujoco"]
    assert len(texts) == 2 and all("QVEL" in t for t in texts)


def test_the_cli_routes_mujocos_warnings(default_handler, capsys):
    assert mujoco.get_mju_user_warning() is None
    cli.main(["validate", str(paths.SCENARIOS / "fig1_blocked.xml")])
    capsys.readouterr()
    assert mujoco.get_mju_user_warning() is mujoco_log._log_warning


def test_a_campaign_run_routes_them_in_its_worker(default_handler, monkeypatch):
    """A spawned or Ray worker starts with MuJoCo's handler: each run routes it first."""
    monkeypatch.setattr(bench, "_run_task", lambda task: {})
    assert bench.run_task(None) == {}
    assert mujoco.get_mju_user_warning() is mujoco_log._log_warning
