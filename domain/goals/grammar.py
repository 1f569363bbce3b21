"""The goal grammar as one short table, an example per form: for `--help` and the docs
(docs/goals-grammar.md holds the same table; a test keeps the two in step)."""

from __future__ import annotations

FORMS: tuple[tuple[str, str], ...] = (
    ("object on a place", "box1 on the press table"),
    ("put / bring / move ... to", "bring the full rotor box to the press table"),
    ("robot at a station", "pr2 at the warehouse; go to the warehouse"),
    ("robot holding an object", "pr2 holding box1; pick up box1"),
    ("several things", "box1 and box2 on the press table"),
    ("any one / each / a count", "a box on table 2; all boxes on table 2; two boxes on table 2"),
    ("the other", "a box on table 1 and the other box on table 2"),
    ("a choice of places", "box1 on the press table or the platform"),
    ("emptiness", "clear the press table; nothing on the platform; clear table 1 onto table 2"),
    ("a robot addressed", "pr2: put the red box on table 2; the little helper brings box1 to table 2"),
)  # fmt: skip
"""(form, example) pairs; clauses join with 'and', commas or semicolons."""


def grammar_table() -> str:
    """The forms as plain text lines, two columns."""
    width = max(len(form) for form, _ in FORMS) + 2
    lines = ["goal forms (join clauses with 'and', ',' or ';'):"]
    lines += [f"  {form:<{width}}{example}" for form, example in FORMS]
    return "\n".join(lines)


def grammar_markdown() -> str:
    """The forms as a Markdown table."""
    rows = [f"| {form} | `{example}` |" for form, example in FORMS]
    return "\n".join(["| form | example |", "| --- | --- |", *rows])
