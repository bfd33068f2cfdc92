"""Every public class, function, method and property of tframe has a docstring that
says what it is (docs/python.md): help(tframe) is the reference a user reads first."""
import inspect
import re

import pytest
import tframe

# pybind11 writes a signature line before the docstring it was given ("name(self: …) ->
# …"), and for an overloaded function "Overloaded function." then "1. name(…)" lines.
_SIGNATURE = re.compile(r"^(\d+\. )?[A-Za-z_][A-Za-z_0-9]*\(.*\)( -> .*)?$")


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


def public_members(cls):
    """The names a user calls: methods, properties, static methods, and the constructor
    (the operators' dunders are documented by the class: what >>, << and ~ mean)."""
    for name, value in vars(cls).items():
        if name.startswith("_") and name != "__init__":
            continue
        yield name, value


def missing():
    out = []
    for name in tframe.__all__:
        obj = getattr(tframe, name)
        if not own_text(getattr(obj, "__doc__", None)):
            out.append(name)
        if not inspect.isclass(obj):
            out += [f"{name}: {s}" for s in overloads_without_text(getattr(obj, "__doc__", None))]
            continue
        if issubclass(obj, BaseException):
            continue
        for member, value in public_members(obj):
            doc = getattr(value, "__doc__", None)
            if isinstance(value, (staticmethod, classmethod)):
                doc = value.__func__.__doc__
            if not own_text(doc):
                out.append(f"{name}.{member}")
            else:
                out += [f"{name}.{member}: {s}" for s in overloads_without_text(doc)]
    return out


@pytest.mark.xfail(reason="issue 27: the docstrings are not all written yet; the message lists the gaps",
                   strict=False)
def test_every_public_name_has_a_docstring():
    gaps = missing()
    assert not gaps, f"{len(gaps)} public names without a docstring:\n  " + "\n  ".join(gaps)


def test_the_checker_sees_a_missing_docstring():
    assert own_text("f(self: tframe.Frame) -> None\n") == ""
    assert own_text("f(self: tframe.Frame) -> None\n\nThe frame's position.") == "The frame's position."
    doc = "Overloaded function.\n\n1. f(x: int) -> int\n\nAn int.\n\n2. f(x: str) -> str\n"
    assert overloads_without_text(doc) == ["2. f(x: str) -> str"]
