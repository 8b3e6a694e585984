"""Every public name of softplan (softplan.__all__), and every public method and property of its
classes, has a docstring of its own (pybind11's generated signature line does not count)."""
import inspect

import softplan


def own_doc(name, obj):
    """The docstring less pybind11's signature line ("name(self: ...) -> ...")."""
    doc = inspect.getdoc(obj) or ""
    lines = [line for line in doc.splitlines() if not line.startswith(f"{name}(")]
    return "\n".join(lines).strip()


def public_members(cls):
    """(qualified name, member) of what the class itself, or a softplan base, defines publicly."""
    for klass in cls.__mro__:
        if not klass.__module__.startswith("softplan"):
            continue
        for name, member in vars(klass).items():
            if not name.startswith("_"):
                yield f"{cls.__name__}.{name}", name, member


def undocumented():
    missing = []
    for name in softplan.__all__:
        obj = getattr(softplan, name)
        if not own_doc(name, obj):
            missing.append(name)
        if inspect.isclass(obj):
            for qualified, short, member in public_members(obj):
                if callable(member) or isinstance(member, property) or hasattr(member, "fget"):
                    if not own_doc(short, member):
                        missing.append(qualified)
    return missing


def test_every_public_name_method_and_property_has_a_docstring():
    assert len(softplan.__all__) >= 9
    assert undocumented() == []


def test_the_check_sees_a_missing_docstring():
    class Bare:
        def method(self):
            pass

    softplan.Bare = Bare
    softplan.__all__.append("Bare")
    try:
        assert undocumented() == ["Bare"]  # defined here, not in softplan: its members are skipped
        Bare.__module__ = "softplan.bare"
        assert undocumented() == ["Bare", "Bare.method"]
    finally:
        softplan.__all__.remove("Bare")
        del softplan.Bare
    # pybind11's signature line alone is no docstring.
    assert own_doc("step", softplan.Simulator.step)
    assert own_doc("x", type("Signed", (), {"__doc__": "x(self: object) -> int\n"})) == ""
