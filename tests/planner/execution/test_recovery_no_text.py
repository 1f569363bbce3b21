"""No code in planner/ or skills/ reads failure text: no regular expression (the ``re`` module)
and no substring, prefix or equality test on the text attributes of outcomes (``reason``,
``message``, ``failed_step``, ``detail``, ``describe()``). Decisions are made on failure kinds
and typed fields (skills.failures); the text is for people."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[3]
SCANNED = ("planner", "skills")
TEXT = frozenset({"reason", "message", "failed_step", "detail"})
# tests of text (a transformation for display, such as split or lower, is not one; a test on
# its result is a comparison with failure text)
STR_METHODS = frozenset({"startswith", "endswith", "find", "rfind", "index", "rindex", "count"})
# the only regular expressions left, neither on failure text: (file, pattern) -> what it is for
ALLOWED_RE = {("planner/console/catalogue.py", "[^a-z0-9_-]+"): "slug of an uploaded file name"}


def _is_text(node: ast.AST, names: frozenset[str] = frozenset()) -> bool:
    """Whether ``node`` holds an outcome's text: a text attribute, a describe() call, or a name
    bound to one of them (``names``) in it."""
    for n in ast.walk(node):
        if isinstance(n, ast.Attribute) and n.attr in TEXT:
            return True
        if isinstance(n, ast.Name) and n.id in names:
            return True
        f = n.func if isinstance(n, ast.Call) else None
        if isinstance(f, ast.Attribute) and f.attr == "describe":
            return True
    return False


def _text_names(scope: ast.AST) -> frozenset[str]:
    """The names a function (or a module's top level) binds to failure text: assigned it, or
    iterating over it."""
    names: frozenset[str] = frozenset()
    for _ in range(3):  # a name bound from a name bound from text, and so on
        bound = set(names)
        for target, value in _bindings(scope):
            if _is_text(value, names):
                bound |= {t.id for t in ast.walk(target) if isinstance(t, ast.Name)}
        names = frozenset(bound)
    return names


def _bindings(scope: ast.AST) -> list[tuple[ast.AST, ast.AST]]:
    """(target, value) of every binding in ``scope``; ``a, b = x, y`` pairs each."""
    out: list[tuple[ast.AST, ast.AST]] = []
    for n in _walk(scope):
        if isinstance(n, ast.Assign):
            out += [(t, n.value) for t in n.targets]
        elif isinstance(n, ast.AnnAssign | ast.AugAssign) and n.value is not None:
            out.append((n.target, n.value))
        elif isinstance(n, ast.For | ast.comprehension):
            out.append((n.target, n.iter))
    pairs = []
    for target, value in out:
        if isinstance(target, ast.Tuple) and isinstance(value, ast.Tuple):
            pairs += list(zip(target.elts, value.elts, strict=False))
        else:
            pairs.append((target, value))
    return pairs


def _walk(scope: ast.AST) -> list[ast.AST]:
    """The nodes of ``scope``; a module's without those inside its functions (their own)."""
    if not isinstance(scope, ast.Module):
        return list(ast.walk(scope))
    funcs = (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)
    out, todo = [], [scope]
    while todo:
        n = todo.pop()
        out.append(n)
        todo += [c for c in ast.iter_child_nodes(n) if not isinstance(c, funcs)]
    return out


def _scopes(tree: ast.Module) -> list[ast.AST]:
    """The functions of a module, and the module itself (its top level)."""
    funcs = (ast.FunctionDef, ast.AsyncFunctionDef)
    return [tree, *(n for n in ast.walk(tree) if isinstance(n, funcs))]


def _re_names(tree: ast.Module) -> set[str]:
    """The names the ``re`` module (or its functions) is bound to in a module."""
    out = set()
    for n in ast.walk(tree):
        if isinstance(n, ast.Import):
            out |= {a.asname or a.name for a in n.names if a.name == "re"}
        elif isinstance(n, ast.ImportFrom) and n.module == "re":
            out |= {a.asname or a.name for a in n.names}
    return out


def _re_pattern(call: ast.Call) -> str | None:
    arg = call.args[0] if call.args else None
    return arg.value if isinstance(arg, ast.Constant) and isinstance(arg.value, str) else None


def violations(source: str, path: str = "<snippet>") -> list[str]:
    """Each place in ``source`` that reads failure text, as "path:line: what"."""
    tree = ast.parse(source)
    regex = _re_names(tree)
    out = {v for scope in _scopes(tree) for v in _scope_violations(scope, regex, path)}
    return sorted(out)


def _scope_violations(scope: ast.AST, regex: set[str], path: str) -> list[str]:
    names = _text_names(scope)

    def is_text(node: ast.AST) -> bool:
        return _is_text(node, names)

    out = []
    for n in _walk(scope):
        what = None
        if isinstance(n, ast.Call):
            f = n.func
            base = f.value if isinstance(f, ast.Attribute) else f
            if isinstance(base, ast.Name) and base.id in regex:
                if (path, _re_pattern(n)) not in ALLOWED_RE:
                    what = "a regular expression"
            elif isinstance(f, ast.Attribute) and f.attr in STR_METHODS and is_text(f.value):
                what = f"{f.attr}() on failure text"
            elif isinstance(f, ast.Attribute) and f.attr == "get" and any(map(is_text, n.args)):
                what = "a lookup keyed by failure text"
        elif isinstance(n, ast.Compare):
            ops = (ast.In, ast.NotIn, ast.Eq, ast.NotEq)
            if any(isinstance(o, ops) for o in n.ops) and any(
                map(is_text, [n.left, *n.comparators])
            ):
                what = "a comparison with failure text"
        elif isinstance(n, ast.Subscript) and is_text(n.slice):
            what = "a lookup keyed by failure text"
        elif isinstance(n, ast.Match) and is_text(n.subject):
            what = "a match on failure text"
        if what is not None:
            out.append(f"{path}:{getattr(n, 'lineno', '?')}: {what}")
    return out


def _sources() -> list[Path]:
    return sorted(p for d in SCANNED for p in (ROOT / d).rglob("*.py"))


def test_no_code_in_planner_or_skills_reads_failure_text() -> None:
    found = [v for p in _sources() for v in violations(p.read_text(), str(p.relative_to(ROOT)))]
    assert not found, "decide on failure kinds and fields, not on text:\n" + "\n".join(found)


def test_the_allowed_regular_expressions_are_still_there() -> None:
    for path, pattern in ALLOWED_RE:
        assert pattern in (ROOT / path).read_text(), f"{path} no longer has {pattern!r}: drop it"


@pytest.mark.parametrize(
    "line",
    [
        "import re\nnamed = set(re.findall(r\"'([^']+)'\", failed.reason))",
        "from re import search\nhit = search('x', result.message)",
        'near = "start pose" in failed.reason',
        'ok = any(n.startswith(f"{other}/") for n in failed.reason.split())',
        'ok = result.ok or "not found anywhere" in result.message',
        'if outcome.failed_step == "planned motion to pregrasp": pass',
        'if outcome.failed_step != "motion away from object": pass',
        'retry = "start" in result.detail.lower()',
        "lift = LIFT.get(str(outcome.failed_step), 0.0)",
        "lift = LIFT[outcome.failed_step]",
        'bad = "object within reach" in failed.describe()',
        'match failed.failed_step:\n    case "lift": pass',
        "why = failed.describe()\nseen[why] += 1",
        "def f(failed):\n    for word in failed.reason.split():\n        if word == 'pr2': pass",
    ],
)
def test_the_check_finds_text_read_back(line: str) -> None:
    assert violations(line), line


@pytest.mark.parametrize(
    "line",
    [
        "log.info('%s failed: %s', call, failed.reason)",
        'out["reason"] = self.reason',
        "if c.detail: parts.append(c.detail)",
        "if failure.kind is PickFailure.NOT_SEEN: pass",
        "if other in failure.in_way: pass",
        "cause = result.message.split(';')[0]",
        "results, failure = run.steps, run.message\nok = [r for r in results if r.ok == 1]",
    ],
)
def test_the_check_lets_text_be_written(line: str) -> None:
    assert not violations(line), line
