"""Every public class, function, method and property of tframe has a docstring that
says what it is (docs/python.md), and every signature names Python types (FrameBatch,
numpy.ndarray), never C++ ones (tframe::Soa<double, 21ul>): help(tframe) is the
reference a user reads first."""
import functools
import inspect
import re
import types

import tframe

# pybind11 writes a signature line before the docstring it was given ("name(self: …) ->
# …"), and for an overloaded function "Overloaded function." then "1. name(…)" lines; a
# property's getter has one without a name ("(self: …) -> …").
_SIGNATURE = re.compile(r"^(\d+\. )?([A-Za-z_][A-Za-z_0-9]*)?\(.*\)( -> .*)?$")
# A string literal in a signature (a default such as source: str = '<urdf>').
_STRING = re.compile(r"'(?:[^'\\]|\\.)*'|\"(?:[^\"\\]|\\.)*\"")


def own_text(doc):
    """The docstring without pybind11's signature lines: what a person wrote."""
    if not doc:
        return ""
    lines = [line for line in doc.splitlines()
             if not _SIGNATURE.match(line.strip()) and line.strip() != "Overloaded function."]
    return "\n".join(lines).strip()


def overloads_without_text(doc):
    """For an overloaded pybind11 function: the signatures that are followed by no text."""
    if not doc or "Overloaded function." not in doc:
        return []
    blocks = re.split(r"\n(?=\d+\. )", doc.split("Overloaded function.", 1)[1].strip())
    return [b.splitlines()[0] for b in blocks if not "\n".join(b.splitlines()[1:]).strip()]


def cpp_signatures(doc):
    """The signature lines of doc that name a C++ type: '::' or '<' outside string
    literals (pybind11 writes the C++ name of a type it does not know as a Python class,
    e.g. tframe::Soa<double, 21ul>; a default without a repr shows as <... object at ...>)."""
    if not doc:
        return []
    return [line.strip() for line in doc.splitlines()
            if _SIGNATURE.match(line.strip()) and re.search(r"::|<", _STRING.sub("''", line))]


def public_members(cls):
    """The names a user calls: methods, properties, static methods, and the constructor
    (the operators' dunders are documented by the class: what >>, << and ~ mean)."""
    for name, value in vars(cls).items():
        if name.startswith("_") and name != "__init__":
            continue
        yield name, value


def doc_of(value):
    """value's own docstring: a static or class method's function's, a slot's from its
    class's __slots__ dict (as help() shows it), and None for a docstring that only
    describes value's type (a functools.partial's is partial's)."""
    if isinstance(value, (staticmethod, classmethod)):
        value = value.__func__
    if isinstance(value, types.MemberDescriptorType):
        slots = getattr(value.__objclass__, "__slots__", None)
        return slots.get(value.__name__) if isinstance(slots, dict) else None
    doc = getattr(value, "__doc__", None)
    if isinstance(value, functools.partial) or (not inspect.isclass(value) and doc is type(value).__doc__):
        return None
    return doc


def signature_docs(cls):
    """Every docstring of cls's members that carries pybind11 signatures, dunders
    included (>> and << name their operand types too), with the member's name."""
    for name, value in vars(cls).items():
        if isinstance(value, property):
            yield name, getattr(value.fget, "__doc__", None)
            yield name, getattr(value.fset, "__doc__", None)
        else:
            yield name, doc_of(value)


def missing(module=tframe):
    """What a user of module would find undocumented: a public name without its own text,
    an overload without text, or a signature that names a C++ type."""
    out = []
    for name in module.__all__:
        obj = getattr(module, name)
        doc = doc_of(obj)
        if not own_text(doc):
            out.append(name)
        if not inspect.isclass(obj):
            out += [f"{name}: {s}" for s in overloads_without_text(doc)]
            out += [f"{name}: C++ type in {s}" for s in cpp_signatures(doc)]
            continue
        if issubclass(obj, BaseException):
            continue
        for member, value in public_members(obj):
            doc = doc_of(value)
            if not own_text(doc):
                out.append(f"{name}.{member}")
            else:
                out += [f"{name}.{member}: {s}" for s in overloads_without_text(doc)]
        for member, doc in signature_docs(obj):
            out += [f"{name}.{member}: C++ type in {s}" for s in cpp_signatures(doc)]
    return out


def test_every_public_name_has_a_docstring_and_python_signatures():
    gaps = missing()
    assert not gaps, f"{len(gaps)} public names without a docstring or with a C++ type:\n  " + "\n  ".join(gaps)


def test_the_checker_sees_a_missing_docstring():
    assert own_text("f(self: tframe.Frame) -> None\n") == ""
    assert own_text("f(self: tframe.Frame) -> None\n\nThe frame's position.") == "The frame's position."
    assert own_text("(self: tframe.Frame) -> numpy.ndarray\n") == ""
    doc = "Overloaded function.\n\n1. f(x: int) -> int\n\nAn int.\n\n2. f(x: str) -> str\n"
    assert overloads_without_text(doc) == ["2. f(x: str) -> str"]


def test_the_checker_sees_a_cpp_type_in_a_signature():
    assert cpp_signatures("f(self: tframe._tframe.FrameBatch) -> tframe::Soa<double, 21ul>\n\nA batch.") == [
        "f(self: tframe._tframe.FrameBatch) -> tframe::Soa<double, 21ul>"]
    assert cpp_signatures("1. f(x: tframe_py::(anonymous namespace)::PyJointStates<float>) -> None")
    assert cpp_signatures("(self: tframe.Robot) -> std::vector<std::string>")
    assert cpp_signatures("f(x: tframe.Frame = <tframe._tframe.Frame object at 0x7f>) -> None")
    # String defaults and text below the signature are what a person wrote, not types.
    assert cpp_signatures("parse_tum(text: str, name: str = '<tum>') -> tframe.Trajectory") == []
    assert cpp_signatures("f(x: int) -> int\n\nLike C++ tframe::deskew, b[::2] and <what>.") == []


def _fn(doc):
    def f():
        pass
    f.__doc__ = doc
    return f


class _Bad:
    """A class whose members show every kind of gap."""

    def good(self):
        """Documented."""

    def undocumented(self):
        pass

    cpp = staticmethod(_fn("cpp(x: int) -> tframe::Soa<double, 21ul>\n\nA batch, named in C++."))
    partial = staticmethod(functools.partial(print, end=""))
    prop = property(lambda self: 1)
    __slots__ = {"slot": "Documented as help() shows it.", "bare": None}
    typed = property(_fn("(self: _Bad) -> tframe::MovingFrame<double>"), doc="A frame.")
    __rshift__ = _fn("__rshift__(self: _Bad, other: tframe::Frame<double>) -> _Bad")


def test_the_walk_finds_every_kind_of_gap_in_a_deliberately_bad_module():
    bad = types.SimpleNamespace(
        __all__=["_Bad", "documented", "undocumented", "cpp_function"], _Bad=_Bad,
        documented=_fn("documented(x: int) -> int\n\nAn int."), undocumented=_fn("undocumented(x: int) -> int"),
        cpp_function=_fn("cpp_function(x: int) -> std::vector<int>\n\nA list."))
    gaps = missing(bad)
    assert gaps == [
        "_Bad.undocumented", "_Bad.partial", "_Bad.prop", "_Bad.bare",
        "_Bad.cpp: C++ type in cpp(x: int) -> tframe::Soa<double, 21ul>",
        "_Bad.typed: C++ type in (self: _Bad) -> tframe::MovingFrame<double>",
        "_Bad.__rshift__: C++ type in __rshift__(self: _Bad, other: tframe::Frame<double>) -> _Bad",
        "undocumented",
        "cpp_function: C++ type in cpp_function(x: int) -> std::vector<int>"], gaps
