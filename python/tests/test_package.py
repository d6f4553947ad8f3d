"""The package's surface: the stubs name what the package exports, the parameter table."""
import ast
import pathlib

import delayswarm as ds


def test_stubs_cover_the_public_names():
    stub = pathlib.Path(ds.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign):
            names.add(node.target.id)
    missing = [n for n in ds.__all__ if n not in names]
    assert not missing, missing


def test_every_table_row_is_a_swarm_keyword():
    s = ds.Swarm(n=3)
    params = s.params
    for p in ds.parameters():
        if p.kinds == 0:
            assert p.name in params, p.name
            if p.name != "nsamples":
                ds.Swarm(**{"n": 3, p.name: params[p.name]})  # each accepted by name


def test_version():
    assert ds.version.count(".") == 2
