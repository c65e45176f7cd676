"""The README's Python example, run as written from the repository's root, and the type stubs
against the module: every public name of the extension is declared in _dtplan.pyi."""
import ast
import contextlib
import io
import os
import re

import dtplan
import dtplan._dtplan as ext

from conftest import SOURCE


def test_the_readme_example_runs_and_prints_the_bounds(cli):
    text = (SOURCE / "README.md").read_text()
    marker = text.index("<!-- python-example")
    block = re.search(r"```python\n(.*?)```", text[marker:], re.S).group(1)
    out = io.StringIO()
    cwd = os.getcwd()
    try:
        os.chdir(SOURCE)
        with contextlib.redirect_stdout(out):
            exec(compile(block, "README.md", "exec"), {})
        j = cli.json("solve", "tests/data/tiger.pomdp", "--algorithm", "sarsop", "--precision", "1e-3")
    finally:
        os.chdir(cwd)
    status, lower, upper, vectors = out.getvalue().split()
    assert (status, float(lower), float(upper), int(vectors)) == (j["status"], j["lower"], j["upper"], j["alpha_vectors"])


def test_stubs_declare_every_public_name():
    stub = ast.parse((SOURCE / "python" / "dtplan" / "_dtplan.pyi").read_text())
    declared = {n.name for n in stub.body if isinstance(n, (ast.ClassDef, ast.FunctionDef))}
    public = {n for n in dir(ext) if not n.startswith("_")}
    assert public <= declared, public - declared
    classes = {n.name: n for n in stub.body if isinstance(n, ast.ClassDef)}

    def members_of(cls):
        own = {m.name for m in cls.body if isinstance(m, ast.FunctionDef)} | {
            m.target.id for m in cls.body if isinstance(m, ast.AnnAssign)}
        for base in cls.bases:
            if isinstance(base, ast.Name) and base.id in classes:
                own |= members_of(classes[base.id])
        return own

    for cls in (c for c in classes.values() if hasattr(ext, c.name)):
        members = members_of(cls)
        inherited = set(dir(ValueError)) if cls.name == "Error" else set()
        actual = {m for m in dir(getattr(ext, cls.name)) if not m.startswith("_")} - inherited
        assert actual <= members | {"from_arrays"}, (cls.name, actual - members)


def test_docstrings_reach_help():
    for f in (dtplan.solve, dtplan.check, dtplan.read_model, dtplan.Task.simulate, dtplan.induce):
        assert f.__doc__ and len(f.__doc__) > 80
