# SPDX-License-Identifier: BSD-3-Clause
"""The type stubs (_core.pyi) name exactly what the compiled module has, and every public
function and class has a docstring."""
import ast
import inspect
import pathlib

import kernelfeedback as kfb
from kernelfeedback import _core

STUBS = pathlib.Path(kfb.__file__).with_name("_core.pyi")
HELPERS = {"ArrayLike", "Array", "Config", "Progress"}  # type aliases of the stub file only


def stub_names():
    tree = ast.parse(STUBS.read_text())
    names = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            names[node.name] = {m.name for m in node.body if isinstance(m, ast.FunctionDef)} | {
                m.target.id for m in node.body if isinstance(m, ast.AnnAssign)}
        elif isinstance(node, ast.FunctionDef):
            names[node.name] = None
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            target = node.targets[0] if isinstance(node, ast.Assign) else node.target
            names[target.id] = None
    return {k: v for k, v in names.items() if k not in HELPERS}


def public(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_stubs_name_what_the_module_has():
    stubs = stub_names()
    assert set(stubs) == public(_core) | {"__version__"}
    for name, members in stubs.items():
        obj = getattr(_core, name)
        if members is None or issubclass(obj, BaseException):
            continue
        assert members - {"__init__", "__call__", "__len__"} == public(obj), name


def test_everything_public_has_a_docstring():
    for name in public(_core):
        obj = getattr(_core, name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            assert obj.__doc__ and obj.__doc__.strip(), name
        elif callable(obj):
            text = obj.__doc__ or ""
            # pybind11 puts the signature first; the description follows it.
            assert len(text.split("\n", 1)[-1].strip()) > 20, name
