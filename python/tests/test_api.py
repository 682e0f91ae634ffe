"""The module's surface: stubs in sync, docstrings everywhere, errors mirroring error.hpp."""

import ast
import inspect
import pydoc
import re
import subprocess
import sys
from pathlib import Path

import pytest

import mrpp
from support import SOURCE_DIR, cli

STUB = Path(mrpp.__file__).with_name("__init__.pyi")


def stub_tree():
    return ast.parse(STUB.read_text())


def public_names(tree):
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)) and not node.name.startswith("_"):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and (not node.target.id.startswith("_")
                                                  or node.target.id == "__version__"):
            names.add(node.target.id)
    return names


def test_stub_ships_beside_the_module():
    assert STUB.exists()
    assert STUB.with_name("py.typed").exists()
    assert STUB.read_text() == (SOURCE_DIR / "python/mrpp/__init__.pyi").read_text()


def test_stub_names_are_the_module_s():
    assert public_names(stub_tree()) == set(mrpp.__all__) | {"__version__"}
    for name in mrpp.__all__:
        assert hasattr(mrpp, name), name


def stub_signature(fn: ast.FunctionDef):
    a = fn.args
    positional = [p.arg for p in a.posonlyargs + a.args]
    defaults = [None] * (len(positional) - len(a.defaults)) + a.defaults
    out = [(n, "positional", d) for n, d in zip(positional, defaults)]
    out += [(p.arg, "keyword", d) for p, d in zip(a.kwonlyargs, a.kw_defaults)]
    return [(n, kind, None if d is None or (isinstance(d, ast.Constant) and d.value is ...)
             else ast.literal_eval(d)) for n, kind, d in out]


def runtime_signature(fn, skip_self=False):
    out = []
    for p in inspect.signature(fn).parameters.values():
        if skip_self and p.name == "self":
            continue
        kind = "keyword" if p.kind is p.KEYWORD_ONLY else "positional"
        default = None if p.default is p.empty else p.default
        out.append((p.name, kind, default))
    return out


def same_signature(stub, runtime):
    """Names and kinds equal; defaults equal wherever the stub spells one out."""
    assert [(n, k) for n, k, _ in stub] == [(n, k) for n, k, _ in runtime]
    for (n, _, d), (_, _, r) in zip(stub, runtime):
        if d is not None:
            assert d == r, n


def test_stub_functions_have_the_module_s_signatures():
    for node in stub_tree().body:
        if isinstance(node, ast.FunctionDef):
            same_signature(stub_signature(node), runtime_signature(getattr(mrpp, node.name)))


def test_stub_classes_have_the_module_s_members():
    for node in stub_tree().body:
        if not isinstance(node, ast.ClassDef) or node.name.startswith("_"):
            continue
        cls = getattr(mrpp, node.name)
        bases = [b.id for b in node.bases]
        if "NamedTuple" in bases:
            fields = [s.target.id for s in node.body if isinstance(s, ast.AnnAssign)]
            assert list(cls._fields) == fields, node.name
            continue
        if any(b.endswith("Error") or b == "Exception" for b in bases):
            for b in bases:
                assert issubclass(cls, getattr(mrpp, b, Exception)), node.name
            continue
        members = {s.name: s for s in node.body if isinstance(s, ast.FunctionDef)}
        if "__init__" in members:
            same_signature(stub_signature(members.pop("__init__"))[1:],
                           runtime_signature(cls.__init__, skip_self=True))
        runtime = {n for n in dir(cls) if not n.startswith("_")}
        assert set(members) == runtime, node.name
        for name, fn in members.items():
            attr = inspect.getattr_static(cls, name)
            if isinstance(attr, property):
                assert any(isinstance(d, ast.Name) and d.id == "property"
                           for d in fn.decorator_list), name
            else:
                same_signature(stub_signature(fn)[1:], runtime_signature(attr, skip_self=True))


def error_classes_of_the_library():
    header = (SOURCE_DIR / "include/mrpp/core/error.hpp").read_text()
    return dict(re.findall(r"class (\w+) : public (?:std::)?(\w+)", header))


def test_errors_mirror_the_library_s():
    classes = error_classes_of_the_library()
    assert classes == {"Error": "runtime_error", "MapError": "Error",
                       "UnknownNameError": "Error", "ConfigError": "Error"}
    for name, base in classes.items():
        cls = getattr(mrpp, name)
        assert issubclass(cls, Exception) and cls.__module__ == "mrpp"
        if base == "Error":
            assert issubclass(cls, mrpp.Error) and cls is not mrpp.Error
        assert cls.__doc__


def public_callables():
    for name in mrpp.__all__:
        obj = getattr(mrpp, name)
        yield name, obj
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for member, value in vars(obj).items():
                if not member.startswith("_") and (callable(value)
                                                   or isinstance(value, property)):
                    yield f"{name}.{member}", value


def test_everything_has_a_docstring():
    assert mrpp.__doc__ and "docs/python.md" in mrpp.__doc__
    for name, obj in public_callables():
        assert obj.__doc__ and len(obj.__doc__.strip()) > 10, name


def test_help_of_simulate_explains_every_argument():
    text = pydoc.render_doc(mrpp.simulate, renderer=pydoc.plaintext)
    for p in inspect.signature(mrpp.simulate).parameters:
        assert p in text, p
    assert "--metrics-json" in text and "trace=True" in text


def test_help_of_the_generator_lists_its_knobs_and_defaults():
    text = pydoc.render_doc(mrpp.generate_polytunnel, renderer=pydoc.plaintext)
    assert "tunnels=4" in text and "row_ends='open'" in text and "headland_diagonals" in text


def test_version_is_the_cli_s():
    assert cli("--version").stdout.strip() == f"mrpp {mrpp.__version__}"


def test_import_needs_neither_numpy_nor_pandas():
    code = "import sys, mrpp; print(sorted({'numpy', 'pandas'} & set(sys.modules)))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_the_interpreter_is_debian_s():
    assert sys.executable == "/usr/bin/python3" or Path(sys.executable).resolve() == \
        Path("/usr/bin/python3").resolve()
    assert Path(mrpp._core.__file__).name.startswith("_core.cpython-")
