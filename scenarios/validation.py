"""Pydantic validation errors as messages that name the key path of the bad value, what was
expected and what was found (``objects[2].size: expected a list of 3 positive numbers, found
[1.2]``)."""

from __future__ import annotations

from typing import Any, get_args

from pydantic import BaseModel, ValidationError, WrapValidator
from pydantic_core import ErrorDetails, PydanticCustomError

Loc = tuple[int | str, ...]

EXPECTED = {
    "float_type": "a number",
    "finite_number": "a finite number",
    "bool_type": "true or false",
    "string_type": "a non-empty string",
    "string_too_short": "a non-empty string",
    "model_type": "a table",
    "list_type": "an array of tables",
}


def expected_as(what: str) -> WrapValidator:
    """Report any error inside a compound value (a pose, a size) as one: ``expected <what>``."""

    def check(value: Any, handler: Any) -> Any:
        try:
            return handler(value)
        except ValidationError as e:
            raise PydanticCustomError("expected", what) from e

    return WrapValidator(check)


def first_problem(e: ValidationError, model: type[BaseModel]) -> str:
    """The first error of ``e`` as a message, and how many more there are."""
    errors = e.errors()
    more = f" (and {len(errors) - 1} more problems)" if len(errors) > 1 else ""
    return describe(errors[0], model) + more


def describe(err: ErrorDetails, model: type[BaseModel]) -> str:
    loc, kind, ctx = err["loc"], err["type"], err.get("ctx", {})
    if kind in ("extra_forbidden", "missing"):
        fields = model_at(model, loc[:-1]).model_fields
        key, where = loc[-1], path(loc[:-1])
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
        expected = EXPECTED.get(kind, err["msg"])
    return f"{path(loc)}expected {expected}, found {err['input']!r}"


def path(loc: Loc) -> str:
    """``key[3].key: `` for a location (empty for the file itself)."""
    text = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".")
    return f"{text}: " if text else ""


def model_at(model: type[BaseModel], loc: Loc) -> type[BaseModel]:
    """The model class of the table or object at ``loc`` inside ``model``."""
    for part in (p for p in loc if isinstance(p, str)):
        pending = [model.model_fields[part].annotation]
        while pending:
            t = pending.pop()
            if isinstance(t, type) and issubclass(t, BaseModel):
                model = t
                break
            pending.extend(get_args(t))
    return model
