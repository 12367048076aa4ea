"""Models built from values that are valid already, without pydantic's per-field loop.

`model_construct` skips validation but still walks every field (defaults, aliases, the
set of fields given); a board placed piece by piece, or an event committed and handed
on, is built by the ten thousand in an evaluation, where that walk cost more than the
work. `built` sets what `model_construct` sets, from a ready dict: the caller's values
must be the model's fields in its field order, defaults included.
"""

from __future__ import annotations

from typing import Any, TypeVar

from pydantic import BaseModel

M = TypeVar("M", bound=BaseModel)
_set_slot = object.__setattr__


def built(cls: type[M], fields: dict[str, Any], fields_set: set[str]) -> M:
    """`cls.model_construct(...)` of `fields` (every field, in field order), with
    `fields_set` the fields the caller gave rather than left to their defaults."""
    model = cls.__new__(cls)
    _set_slot(model, "__dict__", fields)
    _set_slot(model, "__pydantic_fields_set__", fields_set)
    _set_slot(model, "__pydantic_extra__", None)
    _set_slot(model, "__pydantic_private__", None)
    return model
