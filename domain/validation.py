"""Messages for pydantic validation errors that name the key path of the bad value, what was
expected and what was found (``objects[2].size: expected a list of 3 positive numbers, found
[1.2]``), for every file format that pydantic models define."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, get_args

from pydantic import BaseModel, ValidationError, WrapValidator
from pydantic_core import ErrorDetails, PydanticCustomError

Loc = tuple[int | str, ...]

EXPECTED = {
    "float_type": "a number",
    "finite_number": "a finite number",
    "int_type": "an integer",
    "bool_type": "true or false",
    "string_type": "a non-empty string",
    "string_too_short": "a non-empty string",
    "string_pattern_mismatch": "a non-empty string",
    "model_type": "an object",
    "list_type": "an array",
}


def expected_as(what: str) -> WrapValidator:
    """Report any error inside a compound value (a pose, a size) as one: ``expected <what>``."""

    def check(value: Any, handler: Any) -> Any:
        try:
            return handler(value)
        except ValidationError as e:
            raise PydanticCustomError("expected", what) from e

    return WrapValidator(check)


@dataclass(frozen=True)
class Style:
    """How a format spells paths and values: ``root`` starts every path (``$`` in JSON),
    ``found`` renders a found value, ``expected`` overrides :data:`EXPECTED`."""

    root: str
    found: Callable[[object], str]
    expected: Mapping[str, str]


def first_problem(e: ValidationError, model: type[BaseModel], style: Style) -> str:
    """The first error of ``e`` as a message, and how many more there are."""
    errors = e.errors()
    more = f" (and {len(errors) - 1} more problems)" if len(errors) > 1 else ""
    return describe(errors[0], model, style) + more


def describe(err: ErrorDetails, model: type[BaseModel], style: Style) -> str:
    kind, ctx = err["type"], err.get("ctx", {})
    loc, inner = resolve(model, err["loc"])
    if kind in ("extra_forbidden", "missing"):
        fields = inner.model_fields
        key, where = err["loc"][-1], path(style, loc[:-1])
        if kind == "missing":
            required = ", ".join(k for k, f in fields.items() if f.is_required())
            return f"{where}missing key {key!r}; expected keys {required}"
        return f"{where}unknown key {key!r}; allowed keys: {', '.join(fields)}"
    if kind == "expected":
        expected = err["msg"]
    elif kind == "greater_than":
        expected = f"a number > {ctx['gt']:g}"
    elif kind == "greater_than_equal":
        expected = f"a number >= {ctx['ge']:g}"
    elif kind == "too_short":
        expected = f"at least {ctx['min_length']} entry"
    else:
        expected = style.expected.get(kind) or EXPECTED.get(kind, err["msg"])
    return f"{path(style, loc)}expected {expected}, found {style.found(err['input'])}"


def path(style: Style, loc: Loc) -> str:
    """``root.key[3].key: `` for a location (empty for the document itself without a root)."""
    text = style.root + "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc)
    text = text.lstrip(".")
    return f"{text}: " if text else ""


def resolve(model: type[BaseModel], loc: Loc) -> tuple[Loc, type[BaseModel]]:
    """``loc`` without the tags pydantic adds for a union of models (each tag is the chosen
    model's class name), and the model class of the innermost object on the way."""
    clean: list[int | str] = []
    union: dict[str, type[BaseModel]] = {}
    for part in loc:
        if isinstance(part, str) and part in union:
            model, union = union[part], {}
            continue
        clean.append(part)
        if isinstance(part, str) and part in model.model_fields:
            members = _models_in(model.model_fields[part].annotation)
            if len(members) == 1:
                model = members[0]
            union = {m.__name__: m for m in members} if len(members) > 1 else {}
    return tuple(clean), model


def _models_in(annotation: Any) -> list[type[BaseModel]]:
    found, pending = [], [annotation]
    while pending:
        t = pending.pop(0)
        if isinstance(t, type) and issubclass(t, BaseModel):
            found.append(t)
        else:
            pending.extend(get_args(t))
    return found
