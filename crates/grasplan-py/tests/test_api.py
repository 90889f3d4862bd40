"""The type stubs describe the extension module as it is, and everything exported has a
docstring."""

import ast
import inspect
from pathlib import Path

import grasplan
from grasplan import _grasplan

STUBS = Path(grasplan.__file__).with_name("_grasplan.pyi")


def _stub_tree():
    return ast.parse(STUBS.read_text())


def _public(names):
    return {n for n in names if not n.startswith("_")}


def test_the_package_ships_its_stubs_and_marker():
    assert STUBS.is_file()
    assert STUBS.with_name("py.typed").is_file()


def test_the_stubs_name_every_export_and_nothing_else():
    tree = _stub_tree()
    stubbed = {
        node.name
        for node in tree.body
        if isinstance(node, (ast.ClassDef, ast.FunctionDef))
    }
    exported = _public(dir(_grasplan)) - {"grasplan"}
    assert _public(stubbed) == exported
    # The private functions stubbed for grasplan.batch are there too.
    assert all(hasattr(_grasplan, name) for name in stubbed)
    assert set(grasplan.__all__) - {"__version__"} == exported


def test_each_stubbed_class_has_the_members_of_the_runtime_class():
    for node in _stub_tree().body:
        if not isinstance(node, ast.ClassDef):
            continue
        cls = getattr(_grasplan, node.name)
        stubbed = set()
        for item in node.body:
            if isinstance(item, ast.FunctionDef):
                stubbed.add(item.name)
            elif isinstance(item, ast.AnnAssign):
                stubbed.add(item.target.id)
        runtime = _public(name for name in vars(cls))
        if issubclass(cls, BaseException):
            runtime &= {"file", "line", "field"}
        assert _public(stubbed) == runtime, node.name


def test_everything_exported_has_a_docstring():
    for name in grasplan.__all__:
        obj = getattr(grasplan, name)
        if name == "__version__":
            continue
        assert inspect.getdoc(obj), name
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member, value in vars(obj).items():
                if not member.startswith("_"):
                    assert inspect.getdoc(value), f"{name}.{member}"
