"""JSON text for people and programs: nested objects indented, rows of numbers on one line.

``json.dumps(doc, indent=2)`` puts every number of a trajectory row [t, x, y, yaw] on a
line of its own, so a 40 s mission's JSON ran to some 4,200 lines, most of them one
number. :func:`dumps` writes the same document (``json.loads`` gives back what
``json.dumps`` would) with each row on one line: a list that holds no list or object,
and an object in a list (an event, a table's record) that holds none either.
"""

from __future__ import annotations

import json

INDENT = "  "


def dumps(doc) -> str:
    """``doc`` (what :func:`json.dumps` takes) as indented JSON text with its rows (flat
    lists, and flat objects within a list) on one line each."""
    return _encode(doc, 0)


def _encode(value, depth: int, in_list: bool = False) -> str:
    if in_list and isinstance(value, dict) and _flat(value.values()):
        return "{" + ", ".join(f"{_key(k)}: {json.dumps(v)}" for k, v in value.items()) + "}"
    if isinstance(value, dict) and value:
        inner = INDENT * (depth + 1)
        items = (f"{inner}{_key(k)}: {_encode(v, depth + 1)}" for k, v in value.items())
        return "{\n" + ",\n".join(items) + "\n" + INDENT * depth + "}"
    if isinstance(value, (list, tuple)) and not _flat(value):
        inner = INDENT * (depth + 1)
        items = (inner + _encode(v, depth + 1, in_list=True) for v in value)
        return "[\n" + ",\n".join(items) + "\n" + INDENT * depth + "]"
    return json.dumps(value)


def _key(key) -> str:
    """An object key as json.dumps writes it: a string as is, a number or a constant as
    its JSON text in quotes."""
    return json.dumps(key if isinstance(key, str) else json.dumps(key))


def _flat(values) -> bool:
    """Whether none of ``values`` is a list or an object."""
    return not any(isinstance(v, (dict, list, tuple)) for v in values)
