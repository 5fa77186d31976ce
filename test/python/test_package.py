"""The package proloop: what it exports, its stubs and its documentation."""

import ast
import inspect

import proloop
from conftest import TOP

STUBS = TOP / "native" / "python" / "python" / "proloop" / "_native.pyi"


def stubbed():
    """The functions and classes of the stub, each class with its members."""
    tree = ast.parse(STUBS.read_text())
    functions = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
    classes = {node.name: {member.name for member in node.body if isinstance(member, ast.FunctionDef)}
               for node in tree.body if isinstance(node, ast.ClassDef)}
    return functions, classes


def test_the_stubs_name_what_the_module_has_and_nothing_else():
    functions, classes = stubbed()
    assert functions | set(classes) == set(proloop.__all__)
    for name, members in classes.items():
        runtime = {member for member in dir(getattr(proloop, name)) if not member.startswith("_")}
        assert {member for member in members if not member.startswith("_")} == runtime, name


def test_every_public_function_and_method_has_a_docstring():
    for name in proloop.__all__:
        value = getattr(proloop, name)
        assert inspect.getdoc(value), name
        if inspect.isclass(value):
            for member, attribute in vars(value).items():
                if not member.startswith("_"):
                    assert inspect.getdoc(attribute), f"{name}.{member}"


def test_the_constructors_show_their_signatures():
    assert str(inspect.signature(proloop.Cell)).startswith("(description='default', mode='fast', *, factor=1.0")
    defaults = {name: parameter.default for name, parameter in inspect.signature(proloop.Network).parameters.items()
                if parameter.default is not inspect.Parameter.empty}
    assert defaults == proloop.Network.defaults()
