"""Bad scene files raise InputError with the file, line and field the CLI names."""

import shutil

import pytest

import grasplan
from conftest import EXAMPLES


def test_a_missing_scene_file_names_the_file(tmp_path):
    path = tmp_path / "missing.toml"
    with pytest.raises(grasplan.InputError) as e:
        grasplan.plan_scene(path)
    assert e.value.file == str(path)
    assert "cannot read" in str(e.value)
    # One hierarchy: also a grasplan.Error and a ValueError.
    assert isinstance(e.value, grasplan.Error) and isinstance(e.value, ValueError)


def _bulb_with(tmp_path, old: str, new: str):
    shutil.copytree(EXAMPLES / "hands", tmp_path / "hands")
    text = (EXAMPLES / "bulb.toml").read_text()
    assert old in text
    path = tmp_path / "bulb.toml"
    path.write_text(text.replace(old, new, 1))
    line = text[: text.index(old)].count("\n") + 1
    return path, line


def test_an_unknown_field_names_its_line(tmp_path):
    path, line = _bulb_with(tmp_path, "edges = 10\n", "edgez = 10\n")
    with pytest.raises(grasplan.InputError, match="edgez") as e:
        grasplan.plan_scene(path)
    assert e.value.file == str(path)
    assert e.value.line == line


def test_a_bad_value_names_its_field_and_line(tmp_path):
    path, line = _bulb_with(tmp_path, "mu = 0.2\n", "mu = -0.2\n")
    with pytest.raises(grasplan.InputError) as e:
        grasplan.plan_scene(path)
    assert e.value.file == str(path)
    assert e.value.field == "contact.mu"
    assert e.value.line == line
