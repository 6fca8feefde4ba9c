"""Every result names the code that made it: the package's sources, models and libraries."""

import json
import re

from sos_mj import cli, provenance
from tests.helpers import quick_scenario


def write_tree(root, files: dict[str, str]) -> list:
    pairs = []
    for name, text in files.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        pairs.append((root, path))
    return pairs


def test_the_hash_changes_with_any_file_its_name_or_a_library_and_not_with_the_base(tmp_path):
    files = {"sos_mj/a.py": "x = 1\n", "models/r.xml": "<mujoco/>\n"}
    libs = {"mujoco": "4.2.0", "numpy": "2.4.6"}
    first = provenance.content_hash(write_tree(tmp_path / "one", files), libs)
    assert re.fullmatch(r"[0-9a-f]{12}", first)
    # the same files elsewhere, listed in another order: the same version
    moved = write_tree(tmp_path / "two", files)
    assert provenance.content_hash(moved[::-1], libs) == first
    edited = write_tree(tmp_path / "three", {**files, "sos_mj/a.py": "x = 2\n"})
    renamed = write_tree(
        tmp_path / "four", {"sos_mj/b.py": "x = 1\n", "models/r.xml": "<mujoco/>\n"}
    )
    added = write_tree(tmp_path / "five", {**files, "sos_mj/c.py": ""})
    others = [provenance.content_hash(pairs, libs) for pairs in (edited, renamed, added)]
    others.append(provenance.content_hash(moved, {**libs, "mujoco": "4.2.1"}))
    assert len({first, *others}) == 5


def test_the_code_version_covers_the_package_and_the_models_and_is_stable():
    assert provenance.code_version() == provenance.code_version()
    assert re.fullmatch(r"[0-9a-f]{12}", provenance.code_version())
    assert set(provenance.library_versions()) == set(provenance.LIBRARIES)
    assert provenance.library_versions()["mujoco"] == __import__("mujoco").__version__


def test_a_missions_json_names_its_code_version_and_libraries(tmp_path, capsys):
    out = tmp_path / "run.json"
    cli.main(["run", str(quick_scenario(tmp_path)), "--strategy", "ugv_alone", "--json", str(out)])
    capsys.readouterr()
    record = json.loads(out.read_text())
    assert record["code_version"] == provenance.code_version()
    assert record["library_versions"] == provenance.library_versions()
