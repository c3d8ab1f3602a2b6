"""The hand-written stubs python/sqe/_sqe.pyi against the compiled module: the same public names,
the same parameters (names, order, which have defaults) as pybind11's signatures, the same
properties and methods of each class and the same bases of each exception. A binding added or
changed without its stub fails here: edit _sqe.pyi to match."""
import ast
import inspect
import os
import re

import pytest

import sqe
from sqe import _sqe

STUBS = os.path.join(os.path.dirname(sqe.__file__), "_sqe.pyi")


def stub_tree():
    with open(STUBS) as f:
        return ast.parse(f.read(), STUBS)


def stub_members(body):
    """name -> node of the definitions in a module or class body (the first of @overload'ed ones)."""
    members = {}
    for node in body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            members.setdefault(node.name, node)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            members.setdefault(node.target.id, node)
    return members


def split_top_level(text):
    """`text` split at the commas outside brackets."""
    parts, depth, current = [], 0, ""
    for ch in text:
        if ch in "[(":
            depth += 1
        elif ch in "])":
            depth -= 1
        if ch == "," and depth == 0:
            parts.append(current)
            current = ""
        else:
            current += ch
    if current.strip():
        parts.append(current)
    return [p.strip() for p in parts]


def pybind_signatures(name, doc):
    """[(parameter names, names that have a default)] of each signature pybind11 wrote in `doc`."""
    signatures = []
    for line in (doc or "").splitlines():
        match = re.match(r"^(?:\d+\. )?%s\((.*)\) -> " % re.escape(name), line)
        if not match:
            continue
        names, defaulted = [], set()
        for part in split_top_level(match.group(1)):
            parameter = part.split(":")[0].split("=")[0].strip()
            if parameter in ("self", "*args", "**kwargs"):
                continue
            names.append(parameter)
            if " = " in part or "=" in part.split(":")[0]:
                defaulted.add(parameter)
        signatures.append((names, defaulted))
    return signatures


def stub_signatures(node, members):
    """The same for a stub function (all its @overload'ed definitions in `members`' body)."""
    result = []
    for definition in members:
        if isinstance(definition, ast.FunctionDef) and definition.name == node.name:
            arguments = definition.args
            positional = arguments.posonlyargs + arguments.args
            names = [a.arg for a in positional if a.arg != "self"] + [a.arg for a in arguments.kwonlyargs]
            with_default = {a.arg for a in positional[len(positional) - len(arguments.defaults):]} if arguments.defaults else set()
            with_default |= {a.arg for a, d in zip(arguments.kwonlyargs, arguments.kw_defaults) if d is not None}
            result.append((names, with_default))
    return result


def public_names(obj):
    return {n for n in dir(obj) if not n.startswith("_")}


def test_the_package_reexports_the_extension():
    assert public_names(_sqe) <= set(dir(sqe))
    assert sqe.__version__ == _sqe.__version__
    assert os.path.isfile(os.path.join(os.path.dirname(sqe.__file__), "py.typed"))


def test_the_stubs_name_what_the_module_defines():
    members = stub_members(stub_tree().body)
    stubbed = {n for n in members if not n.startswith("_")}
    actual = public_names(_sqe)
    assert sorted(actual - stubbed) == [], "in the module, not in _sqe.pyi"
    assert sorted(stubbed - actual) == [], "in _sqe.pyi, not in the module"
    assert "__version__" in members


def test_functions_have_the_parameters_of_their_bindings():
    tree = stub_tree()
    members = stub_members(tree.body)
    checked = 0
    for name in sorted(public_names(_sqe)):
        value = getattr(_sqe, name)
        if inspect.isclass(value):
            continue
        expected = pybind_signatures(name, value.__doc__)
        assert expected, "no pybind11 signature in the docstring of " + name
        assert stub_signatures(members[name], tree.body) == expected, name
        checked += 1
    assert checked >= 5


@pytest.mark.parametrize("class_name", sorted(n for n in public_names(_sqe) if inspect.isclass(getattr(_sqe, n))))
def test_classes_have_the_members_and_bases_of_their_bindings(class_name):
    cls = getattr(_sqe, class_name)
    node = stub_members(stub_tree().body)[class_name]
    assert isinstance(node, ast.ClassDef), class_name
    assert [ast.unparse(b) for b in node.bases] == [b.__name__ for b in cls.__bases__ if b is not _pybind_object()], class_name
    members = stub_members(node.body)
    own = {n for n in vars(cls) if not n.startswith("_")}
    assert sorted(own ^ {n for n in members if not n.startswith("_")}) == [], class_name
    for name in sorted(own | ({"__init__"} & set(vars(cls)))):
        value = vars(cls)[name]
        if isinstance(value, property):
            decorators = [ast.unparse(d) for d in members[name].decorator_list]
            assert decorators == ["property"], "%s.%s is a read-only property" % (class_name, name)
            continue
        expected = pybind_signatures(name, value.__doc__)
        assert stub_signatures(members[name], node.body) == expected, "%s.%s" % (class_name, name)


def _pybind_object():
    """pybind11's common base of bound classes (not written in stubs)."""
    return _sqe.SmoothingNorm.__bases__[0]


def test_no_argument_is_typed_object():
    """help() shows what to pass: arrays are numpy.typing.ArrayLike, callbacks Callable, never `object`."""
    untyped = []
    for name in sorted(public_names(_sqe)):
        value = getattr(_sqe, name)
        members = [(name, value)]
        if inspect.isclass(value):
            members = [(name + "." + m, f) for m, f in vars(value).items() if m == "__init__" or not m.startswith("_")]
        for label, f in members:
            for line in (getattr(f, "__doc__", None) or "").splitlines():
                match = re.match(r"^(?:\d+\. )?\w+\((.*)\) -> ", line)
                if match and any(re.search(r":\s*object\b", p) for p in split_top_level(match.group(1))):
                    untyped.append(label)
    assert untyped == []
