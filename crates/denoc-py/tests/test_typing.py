"""The type stubs (python/denoc/_denoc.pyi) against the built module, mypy on a typed use of
the API (tests/typing_usage.py), and a docstring on everything public."""

import ast
import dataclasses
import importlib.util
import inspect
import pathlib

import pytest

import denoc
import denoc._denoc as native

HERE = pathlib.Path(__file__).resolve().parent
PACKAGE = HERE.parent / "python" / "denoc"
STUB = PACKAGE / "_denoc.pyi"
USAGE = HERE / "typing_usage.py"

# dunders of the native classes that carry behaviour and must be in the stub when defined
BEHAVIOUR_DUNDERS = {"__getitem__", "__iter__", "__len__", "__contains__", "__reduce__"}


# ---------------------------------------------------------------- the stub, parsed


def _is_property(node):
    return any(isinstance(d, ast.Name) and d.id == "property" for d in node.decorator_list)


def _is_overload(node):
    return any(isinstance(d, ast.Name) and d.id == "overload" for d in node.decorator_list)


def _functions(body):
    """name -> list of FunctionDef (several for an overloaded name)."""
    out = {}
    for node in body:
        if isinstance(node, ast.FunctionDef):
            out.setdefault(node.name, []).append(node)
    return out


def _stub():
    tree = ast.parse(STUB.read_text(encoding="utf-8"))
    functions = _functions(tree.body)
    classes = {n.name: _functions(n.body) for n in tree.body if isinstance(n, ast.ClassDef)}
    variables = {
        n.target.id for n in tree.body if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
    }
    return functions, classes, variables


FUNCTIONS, CLASSES, VARIABLES = _stub()


def _runtime_names():
    names = {k for k in vars(native) if not (k.startswith("__") and k.endswith("__"))}
    return names | {"__version__"}


def _stub_params(defs):
    """(name, kind, default) of the fullest definition (the longest overload), without self."""
    fn = max(defs, key=lambda f: len(f.args.posonlyargs) + len(f.args.args) + len(f.args.kwonlyargs))
    a = fn.args
    positional = a.posonlyargs + a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + list(a.defaults)
    out = []
    for arg, d in zip(positional, defaults):
        kind = "positional_only" if arg in a.posonlyargs else "positional_or_keyword"
        out.append((arg.arg, kind, d))
    if a.vararg:
        out.append((a.vararg.arg, "var_positional", None))
    for arg, d in zip(a.kwonlyargs, a.kw_defaults):
        out.append((arg.arg, "keyword_only", d))
    if a.kwarg:
        out.append((a.kwarg.arg, "var_keyword", None))
    return out, len(defs) > 1


def _compare(where, runtime_obj, defs, method):
    try:
        sig = inspect.signature(runtime_obj)
    except (TypeError, ValueError):  # no text signature: nothing to compare
        return
    params = list(sig.parameters.values())
    stub, overloaded = _stub_params(defs)
    if method:
        assert params and params[0].name == "self", where
        assert stub and stub[0][0] == "self", where
        params, stub = params[1:], stub[1:]
    assert [p.name for p in params] == [s[0] for s in stub], where
    if where.split(".")[-1].startswith("__"):
        return  # slot wrappers: positional-only at runtime, plain in the stub
    for p, (name, kind, default) in zip(params, stub):
        assert p.kind.name.lower() == kind, f"{where}({name}): {p.kind.name} in the module, {kind} in the stub"
        if overloaded:
            continue
        has_default = p.default is not inspect.Parameter.empty
        assert has_default == (default is not None), f"{where}({name}): default given in one only"
        if has_default:
            assert ast.literal_eval(default) == p.default, f"{where}({name}): default {p.default!r}"


# ---------------------------------------------------------------- stub vs runtime


def test_every_module_name_is_in_the_stub_and_back():
    stub = set(FUNCTIONS) | set(CLASSES) | VARIABLES
    runtime = _runtime_names()
    assert runtime - stub == set(), "missing from _denoc.pyi"
    assert stub - runtime == set(), "in _denoc.pyi but not in denoc._denoc"


@pytest.mark.parametrize("name", sorted(FUNCTIONS))
def test_function_signature_matches(name):
    obj = getattr(native, name)
    assert callable(obj) and not inspect.isclass(obj)
    _compare(name, obj, FUNCTIONS[name], method=False)


@pytest.mark.parametrize("cls", sorted(CLASSES))
def test_class_members_match(cls):
    runtime_cls = getattr(native, cls)
    assert inspect.isclass(runtime_cls)
    members = vars(runtime_cls)
    runtime = {k for k in members if not k.startswith("__")} | (BEHAVIOUR_DUNDERS & set(members))
    stub = CLASSES[cls]
    assert runtime - set(stub) == set(), f"{cls}: missing from _denoc.pyi"
    assert set(stub) - set(dir(runtime_cls)) == set(), f"{cls}: in _denoc.pyi but not at runtime"
    for name, defs in stub.items():
        attr = inspect.getattr_static(runtime_cls, name)
        where = f"{cls}.{name}"
        if any(_is_property(d) for d in defs):
            assert inspect.isgetsetdescriptor(attr), f"{where} is a property in the stub only"
        else:
            assert callable(attr), f"{where} is a method in the stub only"
            assert not inspect.isgetsetdescriptor(attr), f"{where} is a property at runtime"
            _compare(where, getattr(runtime_cls, name), defs, method=True)


def test_the_stub_is_seen_by_the_package():
    # PEP 561: py.typed marks the package; the stub sits next to the extension module, in
    # the sources and in the package that is imported (an installed wheel or a develop build)
    assert (PACKAGE / "py.typed").exists()
    installed = pathlib.Path(native.__file__).parent
    assert (installed / "py.typed").exists()
    assert (installed / "_denoc.pyi").read_text(encoding="utf-8") == STUB.read_text(encoding="utf-8")
    assert not (PACKAGE / "__init__.pyi").exists(), "__init__.py's imports are read directly"


def test_overloads_cover_only_what_the_module_has():
    overloaded = {f"{c}.{n}" for c, fs in CLASSES.items() for n, d in fs.items() if all(map(_is_overload, d))}
    assert overloaded == {"Simulation.get", "Simulation.to_csv", "Simulation.to_json"}


# ---------------------------------------------------------------- mypy


def test_mypy_strict_passes_on_the_typed_usage_and_the_package(tmp_path):
    pytest.importorskip("mypy")
    from mypy import api

    args = ["--strict", "--cache-dir", str(tmp_path / "cache"), str(USAGE), str(PACKAGE)]
    out, err, status = api.run(args)
    assert status == 0, out + err
    assert "Success: no issues found" in out


def test_mypy_rejects_a_misuse(tmp_path):
    """The stub types things: an Optional robot used unchecked and a wrong keyword fail."""
    pytest.importorskip("mypy")
    from mypy import api

    bad = tmp_path / "bad.py"
    bad.write_text(
        "import denoc\n"
        "d = denoc.simplify(denoc.load('saha2006-fig3'))\n"
        "d.robot.gim([0.0])\n"
        "denoc.load('ur5', tips='x')\n"
        "x: str = denoc.load('ur5').gim([0.0] * 6)\n"
    )
    out, _, status = api.run(["--strict", "--cache-dir", str(tmp_path / "cache"), str(bad)])
    assert status == 1
    assert "union-attr" in out and "call-arg" in out and "assignment" in out, out


def test_the_typed_usage_runs():
    spec = importlib.util.spec_from_file_location("typing_usage", USAGE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.main()


# ---------------------------------------------------------------- docstrings


def _inherited_doc(cls, name):
    for base in cls.__mro__[1:]:
        if name in vars(base):
            return getattr(vars(base)[name], "__doc__", None)
    return None


def _public():
    """(qualified name, object, owner class or None, attribute name) of everything public."""
    out = []
    for name in denoc.__all__:
        obj = getattr(denoc, name)
        if not (callable(obj) or inspect.isclass(obj)):
            continue  # __version__
        out.append((name, obj, None, name))
        if inspect.isclass(obj):
            for attr in sorted(vars(obj)):
                if not attr.startswith("_"):
                    out.append((f"{name}.{attr}", inspect.getattr_static(obj, attr), obj, attr))
    return out


@pytest.mark.parametrize("where,obj,owner,attr", _public(), ids=[p[0] for p in _public()])
def test_every_public_name_has_its_own_docstring(where, obj, owner, attr):
    if owner is not None and not (callable(obj) or inspect.isdatadescriptor(obj) or isinstance(obj, property)):
        # a data attribute (a dataclass field's default, Error.kind): the class documents it
        assert f"``{attr}``" in (owner.__doc__ or ""), f"{where} is not described in the class docstring"
        return
    doc = obj.__doc__ if not inspect.isclass(obj) else vars(obj).get("__doc__")
    assert doc and doc.strip(), f"{where} has no docstring"
    if owner is not None:
        assert doc != _inherited_doc(owner, attr), f"{where} only has the inherited docstring"
    if inspect.isclass(obj) and dataclasses.is_dataclass(obj):
        for f in dataclasses.fields(obj):
            assert f"``{f.name}``" in doc, f"{where}: field {f.name} is not described"
    assert len(doc.strip()) >= 12, f"{where}: {doc!r} says too little"
