"""The random scenario generator: valid, safe, reproducible files, written atomically."""

from __future__ import annotations

import ast
import functools
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from sos_mj.experiments.generate import generate_scenario
from sos_mj.experiments.safe_route import safe_path
from sos_mj.scenario.generate import (
    CLEARANCE,
    CT_RANGE,
    KEEP_OUT,
    MUD_KEEP_OUT,
    GenerationError,
    write_scenario,
)
from sos_mj.scenario.load import load_scenario

SEEDS = range(30)


@functools.cache
def _text(seed: int, **options) -> str:
    return generate_scenario(seed, **options)


def _load(tmp_path, text: str, name: str = "scenario"):
    path = tmp_path / f"{name}.xml"
    path.write_text(text)
    return load_scenario(path).info


@pytest.mark.parametrize("seed", SEEDS)
def test_generated_scenario_loads_and_has_a_safe_path(tmp_path, seed):
    info = _load(tmp_path, _text(seed))
    assert (len(info.obstacles), len(info.mud), len(info.water)) == (8, 2, 2)
    assert info.bounds == pytest.approx((-8.0, 8.0, -5.0, 5.0))
    # the route the generator guarantees, and the one a UGV of RADIUS needs
    assert safe_path(info, clearance=CLEARANCE) is not None
    path = safe_path(info)
    assert path is not None
    assert not info.water_at(path.xy).any()
    assert not info.obstacle_at(path.xy).any()


@pytest.mark.parametrize("seed", SEEDS)
def test_generated_layout_keeps_its_rules(tmp_path, seed):
    info = _load(tmp_path, _text(seed))
    x0, x1, _, _ = info.bounds
    start, goal = np.array(info.start[:2]), np.array(info.goal)
    assert start[0] < x0 + 2.0 and goal[0] > x1 - 2.0  # west end, east end
    heading = np.arctan2(*(goal - start)[::-1])
    assert info.start[2] == pytest.approx(heading, abs=np.radians(0.1))  # facing the goal
    for end in (start, goal):
        assert not info.obstacle_at(end, pad=KEEP_OUT - 0.01)
        assert not info.water_at(end, pad=KEEP_OUT - 0.01)
        assert info.ct_at(end) == 1.0
        for patch in info.mud:
            assert not patch.footprint.contains(end, pad=MUD_KEEP_OUT - 0.01)
    for patch in info.mud:
        assert CT_RANGE[0] <= patch.ct <= CT_RANGE[1]
    for shape in info.obstacles:
        assert shape.kind in ("box", "ellipse")
        assert shape.height == pytest.approx(0.6)
    for shape in info.water + tuple(p.footprint for p in info.mud):
        assert shape.height < 0.01


def test_some_generated_hazards_lie_on_the_straight_route(tmp_path):
    # The generator puts water where a UGV driving at the goal meets it, in some seeds at least.
    crossing = 0
    for seed in SEEDS:
        info = _load(tmp_path, _text(seed))
        line = np.linspace(info.start[:2], info.goal, 400)
        crossing += bool(info.water_at(line).any())
    assert 3 <= crossing < len(SEEDS)


def test_same_seed_gives_the_same_text():
    assert generate_scenario(7) == generate_scenario(7) == _text(7)
    options = {"size": (12.0, 8.0), "n_obstacles": 5, "n_mud": 1, "n_water": 3}
    assert generate_scenario(7, **options) == generate_scenario(7, **options)


def test_same_seed_gives_the_same_text_in_a_fresh_interpreter():
    code = (
        "from sos_mj.experiments.generate import generate_scenario\n"
        "print(generate_scenario(3), end='')"
    )
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    assert out.stdout == _text(3)


def test_different_seeds_give_different_scenarios():
    texts = {_text(seed) for seed in SEEDS}
    assert len(texts) == len(SEEDS)
    bodies = {text.split("<worldbody>")[1] for text in texts}
    assert len(bodies) == len(SEEDS)


@pytest.mark.parametrize(
    ("size", "n_obstacles", "n_mud", "n_water"),
    [
        ((16.0, 10.0), 0, 0, 0),
        ((16.0, 10.0), 12, 0, 0),
        ((16.0, 10.0), 3, 4, 1),
        ((12.0, 6.0), 5, 1, 3),
        ((24.0, 14.0), 20, 3, 4),
    ],
)
def test_options_set_the_arena_and_the_counts(tmp_path, size, n_obstacles, n_mud, n_water):
    text = generate_scenario(11, size=size, n_obstacles=n_obstacles, n_mud=n_mud, n_water=n_water)
    info = _load(tmp_path, text)
    assert (len(info.obstacles), len(info.mud), len(info.water)) == (n_obstacles, n_mud, n_water)
    assert info.size == pytest.approx(size)
    assert safe_path(info) is not None
    assert f"n_obstacles={n_obstacles}, n_mud={n_mud}, n_water={n_water}" in text


def test_name_sets_the_model_name(tmp_path):
    info = _load(tmp_path, generate_scenario(2, name="env99_custom"), name="other")
    assert info.name == "env99_custom"
    assert _load(tmp_path, _text(2)).name == "random_2"


def test_impossible_request_raises_after_bounded_attempts():
    with pytest.raises(GenerationError, match="seed 1 after 3 attempts"):
        generate_scenario(1, size=(4.0, 2.5), n_obstacles=0, n_mud=0, n_water=2, max_attempts=3)


@pytest.mark.parametrize(
    "kwargs",
    [
        {"seed": -1},
        {"seed": 1.5},
        {"seed": True},
        {"seed": 0, "size": (3.0, 10.0)},
        {"seed": 0, "size": (16.0, float("nan"))},
        {"seed": 0, "n_obstacles": -1},
        {"seed": 0, "n_mud": 1.0},
        {"seed": 0, "max_attempts": 0},
        {"seed": 0, "name": "bad name"},
        {"seed": 0, "name": 'q"uote'},
        {"seed": 0, "name": "a--b"},
    ],
)
def test_bad_arguments_raise_value_error(kwargs):
    with pytest.raises(ValueError):
        generate_scenario(**kwargs)


def test_write_scenario_writes_the_text(tmp_path):
    target = tmp_path / "out.xml"
    assert write_scenario(_text(0), target) == target
    assert target.read_text() == _text(0)
    assert load_scenario(target).info.name == "random_0"
    write_scenario(_text(1), target)  # replaces an existing file
    assert target.read_text() == _text(1)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.xml"]


def _boom(*args, **kwargs):
    raise OSError("disk full")


@pytest.mark.parametrize("failing", ["fsync", "replace"])
def test_failed_write_leaves_no_file(tmp_path, monkeypatch, failing):
    from sos_mj import files

    monkeypatch.setattr(files.os, failing, _boom)
    target = tmp_path / "out.xml"
    with pytest.raises(files.OutputError, match="out.xml: cannot write: disk full"):
        write_scenario(_text(0), target)
    assert list(tmp_path.iterdir()) == []


def test_failed_write_keeps_the_previous_file(tmp_path, monkeypatch):
    target = tmp_path / "out.xml"
    target.write_text("previous")
    from sos_mj import files

    monkeypatch.setattr(files.os, "replace", _boom)
    with pytest.raises(files.OutputError, match="cannot write: disk full"):
        write_scenario(_text(0), target)
    assert target.read_text() == "previous"
    assert [p.name for p in tmp_path.iterdir()] == ["out.xml"]


def test_write_scenario_into_a_missing_directory_fails_cleanly(tmp_path):
    from sos_mj.files import OutputError

    with pytest.raises(OutputError, match="out.xml: cannot write: No such file"):
        write_scenario(_text(0), tmp_path / "missing" / "out.xml")
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------------------------------------
# Relief (the physics of relief worlds: tests/physics/test_relief.py)


def test_relief_zero_writes_the_shipped_generated_suite_files_byte_for_byte():
    # env11 ... env20 record the call that wrote them; relief 0 must reproduce them exactly
    suite = Path(__file__).resolve().parents[2] / "scenarios" / "suite"
    for stem in ("env11_random_s11", "env20_random_s20"):
        shipped = (suite / f"{stem}.xml").read_text()
        call = re.search(r"generate_scenario\((.*)\)\n", shipped).group(1)
        keywords = ast.parse(f"f({call})", mode="eval").body.keywords
        kwargs = {k.arg: ast.literal_eval(k.value) for k in keywords}
        assert generate_scenario(**kwargs, relief=0.0) == shipped
        assert generate_scenario(**kwargs) == shipped


def test_relief_writes_a_heightfield_floor_and_names_it_in_the_header(tmp_path):
    text = generate_scenario(4, relief=0.03)
    assert "relief=0.03)" in text and 'hfield="terrain"' in text and 'type="plane"' not in text
    info = _load(tmp_path, text)
    assert info.bounds == pytest.approx((-8.0, 8.0, -5.0, 5.0))
    assert info == _load(tmp_path, _text(4), "flat")  # same layout as on the plane


@pytest.mark.parametrize("relief", [-0.01, 0.11, float("nan"), True, "0.05"])
def test_bad_relief_raises_value_error(relief):
    with pytest.raises(ValueError, match="relief"):
        generate_scenario(0, relief=relief)


def test_cli_generate_relief(tmp_path, capsys):
    from sos_mj import cli

    out = tmp_path / "relief.xml"
    assert cli.main(["generate", "--seed", "4", "--relief", "0.03", "-o", str(out)]) == 0
    assert out.read_text() == generate_scenario(4, relief=0.03)
    capsys.readouterr()
    for bad in ("0.2", "-1", "x"):
        with pytest.raises(SystemExit) as exit_:
            cli.main(["generate", "--seed", "4", "--relief", bad, "-o", str(out)])
        assert exit_.value.code == 2
        err = capsys.readouterr().err
        assert err.startswith("error:") and err.count("\n") == 1 and "--relief" in err


@pytest.mark.parametrize(
    ("size", "counts", "limit"),
    [
        ((16.0, 10.0), (31, 1, 1), 32),  # 0.2 per m²
        ((100.0, 100.0), (39, 1, 1), 40),  # MAX_FEATURES
        ((16.0, 10.0), (10**9, 2, 2), 32),  # answered at once, not placed one by one
    ],
)
def test_too_many_geoms_for_the_arena_are_refused_at_once(size, counts, limit):
    from sos_mj.scenario.generate import FEATURE_DENSITY, MAX_FEATURES

    assert limit == min(MAX_FEATURES, int(FEATURE_DENSITY * size[0] * size[1]))
    with pytest.raises(ValueError, match=f"too many for a .* arena: at most {limit} "):
        generate_scenario(1, size=size, n_obstacles=counts[0], n_mud=counts[1], n_water=counts[2])


def test_an_arena_over_the_map_budget_is_refused_before_any_map(tmp_path):
    with pytest.raises(ValueError, match=r"arena 2000 x 2000 m needs 4e\+08 map cells"):
        generate_scenario(1, size=(2000.0, 2000.0))


def test_write_scenario_never_replaces_what_is_not_a_regular_file(tmp_path):
    import os

    from sos_mj.files import OutputError

    os.mkfifo(tmp_path / "pipe.xml")
    with pytest.raises(OutputError, match="is a FIFO"):
        write_scenario(_text(0), tmp_path / "pipe.xml")
    assert [p.name for p in tmp_path.iterdir()] == ["pipe.xml"]


def test_the_package_generator_keeps_only_draws_its_route_check_accepts(monkeypatch):
    from sos_mj.scenario import generate

    def no_files(*args, **kwargs):
        raise AssertionError("the generator wrote a file to check a draw")

    monkeypatch.setattr("tempfile.TemporaryDirectory", no_files)
    seen = []

    def route(info, clearance):
        seen.append((info.name, clearance))
        return len(seen) >= 2  # refuse the first loadable draw

    generate.generate_scenario(3, route=route)
    assert seen[0] == ("random_3", CLEARANCE) and len(seen) == 2
    with pytest.raises(GenerationError, match="no valid scenario for seed 3 after 5 attempts"):
        generate.generate_scenario(3, max_attempts=5, route=lambda info, clearance: False)
