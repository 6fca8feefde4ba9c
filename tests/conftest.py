"""Shared fixtures: EGL for rendering tests, small scenario files, and a sandbox that keeps
the tests from writing outside the repository and the system temp folder."""

import os
import secrets
import shutil
import tempfile
from pathlib import Path

from sos_mj.gl import choose_backend  # noqa: E402

choose_backend()

# One folder in the system temp folder for what libraries would keep in the home folder or
# /tmp: Ray's sessions (RAY_TMPDIR) and its auth token (else ~/.ray/auth_token), and
# matplotlib's cache. Set before anything imports them; removed when the session ends.
SANDBOX = Path(tempfile.mkdtemp(prefix="sos-mj-tests-"))  # short: Ray's socket paths
_ENV = {
    "RAY_TMPDIR": str(SANDBOX),
    "RAY_AUTH_TOKEN_PATH": str(SANDBOX / "ray_auth_token"),
    "RAY_USAGE_STATS_ENABLED": "0",
    "MPLCONFIGDIR": str(SANDBOX / "matplotlib"),
}
_SAVED = {key: os.environ.get(key) for key in _ENV}
os.environ.update(_ENV)
(SANDBOX / "ray_auth_token").write_text(secrets.token_hex(32))
(SANDBOX / "ray_auth_token").chmod(0o600)
try:  # hypothesis' own cache (.hypothesis/) goes there too
    from hypothesis.configuration import set_hypothesis_home_dir

    set_hypothesis_home_dir(SANDBOX / "hypothesis")
except ImportError:
    pass

import pytest  # noqa: E402

from sos_mj.scenario.load import load_scenario  # noqa: E402
from sos_mj.sim.mujoco_log import route_warnings  # noqa: E402

# as the CLI does: the tests that make MuJoCo warn on purpose leave no MUJOCO_LOG.TXT in the
# checkout and no line on standard output
route_warnings()

# s: a test of the default run (not marked slow) that takes longer has hung; the slowest
# takes about 100 s with its module's fixture. It then fails with its stack (pytest-timeout)
# instead of running CI out of time.
HUNG_AFTER_S = 400


# The modules that take 30 s or more (summed over their tests, --durations on two workers at
# stop 53), longest first. They run before all others, so that a two-worker run ends on the
# many short modules instead of on one long module while the other worker idles: with
# xdist's default order (modules with the most tests first) these came last, each a worker's
# whole tail. Order only; what runs is unchanged.
LONGEST_FIRST = (
    "tests/mission/test_uav.py",
    "tests/interop/test_calibrate.py",
    "tests/mission/test_missions.py",
    "tests/experiments/test_fidelity.py",
    "tests/test_cli.py",
    "tests/mission/test_shipped_bounds.py",
    "tests/experiments/test_bench.py",
    "tests/experiments/test_ablation.py",
    "tests/physics/test_stepping.py",
    "tests/mission/test_prediction.py",
    "tests/physics/test_mud.py",
)
_missing = [m for m in LONGEST_FIRST if not (Path(__file__).parents[1] / m).is_file()]
assert not _missing, f"LONGEST_FIRST names modules that are gone: {_missing}"


def pytest_collection_modifyitems(config, items):
    rank = {module: i for i, module in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.nodeid.split("::")[0], len(rank)))  # stable
    for item in items:
        if item.get_closest_marker("slow") is None and item.get_closest_marker("timeout") is None:
            item.add_marker(pytest.mark.timeout(HUNG_AFTER_S))


@pytest.fixture(scope="session", autouse=True)
def _sandbox():
    """Yield the sandbox folder; afterwards stop Ray, restore the environment, remove it."""
    yield SANDBOX
    try:
        import ray

        if ray.is_initialized():
            ray.shutdown()
    except ImportError:
        pass
    for key, value in _SAVED.items():
        if value is None:
            os.environ.pop(key, None)
        else:
            os.environ[key] = value
    shutil.rmtree(SANDBOX, ignore_errors=True)


@pytest.fixture
def make_scenario(tmp_path):
    """Write an inline scenario (the <worldbody> body text) and load it."""

    def make(worldbody: str, custom: str = "", name: str = "fixture", asset: str = ""):
        path = tmp_path / f"{name}.xml"
        custom_block = f"<custom>{custom}</custom>" if custom else ""
        asset_block = f"<asset>{asset}</asset>" if asset else ""
        path.write_text(
            f'<mujoco model="{name}">{custom_block}{asset_block}<worldbody>{worldbody}'
            "</worldbody></mujoco>"
        )
        return load_scenario(path)

    return make
