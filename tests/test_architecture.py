"""The package's data flow points one way, and the code is lint-clean."""

import ast
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "sos_mj"

# models → scenario → sim → sensing → mapping → planning → agents → mission
# → render/experiments/interop → cli
# The scenario package (format, semantics, loading, world composition, the generator) sits
# under the stateful world: it composes the robot and terrain models of sim (groups, mud,
# paths, rosbot) and nothing else of sim, while sim's World and particle engine build on it.
# fmt: off
LAYERS = [
    "scenario", "sim", "sensing", "mapping", "planning", "agents", "mission", "render",
    "experiments",
]
# what each layer must never import (everything downstream of it, and for the pure
# layers the simulator itself)
FORBIDDEN = {
    # the generator checks a draw's route with a function it is given (experiments gives A*)
    "scenario": {
        "sensing", "mapping", "planning", "agents", "mission", "render", "experiments", "cli",
        "sim.world", "sim.particles", "sim.quadrotor", "sim.sysid_fit",
    },
    "sim": {"sensing", "mapping", "planning", "agents", "mission", "render", "experiments", "cli"},
    "sensing": {"mapping", "planning", "agents", "mission", "render", "experiments", "cli"},
    "mapping": {
        "planning.astar", "agents", "mission", "render", "experiments", "cli", "sensing",
        "scenario",
    },
    "planning": {
        "scenario", "sim", "sensing", "mapping", "agents", "mission", "render", "experiments",
        "cli",
    },
    "agents": {"scenario", "sim", "mission", "render", "experiments", "cli"},
    "mission": {"render", "experiments", "cli"},
    # bags, Foxglove and calibration sit beside render/experiments, fed by a mission observer
    "render": {"interop", "cli"},
    "interop": {"cli"},
}
# fmt: on
for _layer in ("scenario", "sim", "sensing", "mapping", "planning", "agents", "mission"):
    FORBIDDEN[_layer] = FORBIDDEN[_layer] | {"interop"}
# the pure layers may not touch MuJoCo at all (scenario.semantics is plain data)
NO_MUJOCO = {"mapping", "planning", "agents", "scenario/semantics.py", "scenario/format.py"}
# plain data every layer may read: what is where in a scenario
SHARED = ("scenario.semantics",)


def imports_of(path: Path) -> set[str]:
    names = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
            names.update(f"{node.module}.{alias.name}" for alias in node.names)
    return names


@pytest.mark.parametrize("layer", sorted(FORBIDDEN))
def test_layer_imports_point_downstream_only(layer):
    for path in (PACKAGE / layer).rglob("*.py"):
        for name in imports_of(path):
            if not name.startswith("sos_mj."):
                continue
            target = name.removeprefix("sos_mj.")
            if target.startswith(SHARED):
                continue  # plain data shared by all layers
            for banned in FORBIDDEN[layer]:
                assert not (target == banned or target.startswith(banned + ".")), (
                    f"{path}: imports {name}"
                )


@pytest.mark.parametrize("layer", sorted(NO_MUJOCO))
def test_pure_layers_never_import_mujoco(layer):
    paths = [PACKAGE / layer] if layer.endswith(".py") else (PACKAGE / layer).rglob("*.py")
    for path in paths:
        assert not any(n == "mujoco" or n.startswith("mujoco.") for n in imports_of(path)), path


def test_scenario_format_and_semantics_stand_alone():
    """Format and semantics are read by every layer: they import nothing else of sos_mj."""
    for name in ("format.py", "semantics.py"):
        path = PACKAGE / "scenario" / name
        assert not [n for n in imports_of(path) if n.startswith("sos_mj.")], path


def test_the_scenario_package_init_imports_nothing():
    """Importing scenario.semantics from a pure layer must not load the loader (MuJoCo)."""
    assert not imports_of(PACKAGE / "scenario" / "__init__.py")


# The ground truth (the stateful world, the scenario loader and world composition, the
# rasterised truth map) may reach the runner, the UAV's body (its sensors), the recorder
# and the experiments' scoring only: never an agent, nor a strategy's wiring.
# fmt: off
GROUND_TRUTH = (
    "sim.world", "scenario.load", "scenario.compose", "scenario.generate",
    "mapping.truth.rasterise", "mission.bodies",
)
# fmt: on
SEES_NO_TRUTH = [
    *sorted((PACKAGE / "agents").rglob("*.py")),
    PACKAGE / "mission" / "proposed.py",
    PACKAGE / "mission" / "uav_explore.py",
    PACKAGE / "mission" / "refinement.py",
    PACKAGE / "mission" / "prediction.py",
]


@pytest.mark.parametrize("path", SEES_NO_TRUTH, ids=lambda p: p.name)
def test_agents_and_strategies_never_import_the_ground_truth(path):
    for name in imports_of(path):
        target = name.removeprefix("sos_mj.")
        for banned in GROUND_TRUTH:
            assert not (target == banned or target.startswith(banned + ".")), (
                f"{path}: imports {name}"
            )


def test_library_code_never_prints():
    for path in PACKAGE.rglob("*.py"):
        if path.name in {"cli.py", "__main__.py"}:
            continue
        tree = ast.parse(path.read_text())
        main_guard = [
            n for n in tree.body if isinstance(n, ast.If) and "__main__" in ast.unparse(n.test)
        ]
        guarded = {id(x) for g in main_guard for x in ast.walk(g)}
        for node in ast.walk(tree):
            if isinstance(node, ast.Call) and getattr(node.func, "id", None) == "print":
                assert id(node) in guarded, f"{path}:{node.lineno} prints"


def test_ruff_is_clean():
    ruff = shutil.which("ruff") or str(Path(sys.executable).with_name("ruff"))
    if not Path(ruff).exists():
        pytest.skip("ruff is not installed (it comes with the 'test' extra)")
    root = PACKAGE.parent
    targets = [name for name in ("sos_mj", "tests", "benchmarks") if (root / name).is_dir()]
    proc = subprocess.run([ruff, "check", *targets], cwd=root, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
