# SPDX-License-Identifier: BSD-3-Clause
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
        elif isinstance(node, ast.ImportFrom):  # from . import h5md as h5md: a re-export
            names.update(a.asname for a in node.names if a.asname == a.name)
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


def _snippet(path):
    text = pathlib.Path(path).read_text()
    start = text.index("<!-- readme-snippet: python-package -->")
    block = text[start:text.index("<!-- /readme-snippet -->", start)]
    return "\n".join(l for l in block.splitlines()[1:] if not l.startswith("```"))


def test_the_five_lines_of_the_readme_and_docs(capsys):
    root = pathlib.Path(__file__).resolve().parents[2]
    code = _snippet(root / "README.md")
    assert code == _snippet(root / "docs" / "python.md")
    assert len(code.strip().splitlines()) == 5
    exec(compile(code, "README.md", "exec"), {})
    assert capsys.readouterr().out.startswith("rotating 0.01184894029193")
