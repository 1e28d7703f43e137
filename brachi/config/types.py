"""The value types every model of brachi's files shares. Units are the fields' own."""

from __future__ import annotations

from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

__all__ = ["Finite", "Int", "Name", "Strict"]

# Numbers are strict: an int or float is a number, but true/false and quoted text are not
# (pydantic's lax mode would read `true` as 1.0 and "0.4" as 0.4).
Finite = Annotated[float, Field(strict=True, allow_inf_nan=False)]
Int = Annotated[int, Field(strict=True)]
Name = Annotated[str, Field(min_length=1, pattern=r"^[A-Za-z_][A-Za-z0-9_ ]*$")]


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, strict=False, defer_build=True)

