"""Shared vocabulary and the strict base model every YAML document kind builds on."""

from __future__ import annotations

import difflib
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

__all__ = [
    "EXERCISES",
    "MODES",
    "TOLERANCES",
    "PAPER_PATTERNS",
    "ExerciseId",
    "ModeId",
    "ToleranceId",
    "Slug",
    "StrictModel",
]

# Order matters: these tuples define the integer codes the compiler hands to the kernels.
EXERCISES: tuple[str, ...] = ("abduction", "flexion", "rotation")
MODES: tuple[str, ...] = ("assistive", "active", "resistive")
TOLERANCES: tuple[str, ...] = ("low", "average", "high")
PAPER_PATTERNS: tuple[str, ...] = (
    "struggling_day",
    "drastic_decline",
    "slow_decline",
    "linear",
    "good_day",
    "linear_increase",
)

ExerciseId = Literal["abduction", "flexion", "rotation"]
ModeId = Literal["assistive", "active", "resistive"]
ToleranceId = Literal["low", "average", "high"]
Slug = Annotated[
    str,
    Field(
        pattern=r"^[a-z][a-z0-9_]*$",
        max_length=64,
        description="Lower-case identifier: letters, digits and underscores, from a letter.",
    ),
]


def _field_names(model: type[BaseModel]) -> list[str]:
    return sorted((info.alias or name) for name, info in model.model_fields.items())


class StrictModel(BaseModel):
    """Base of every schema model: unknown keys are errors, docstrings become field help."""

    model_config = ConfigDict(
        extra="forbid",
        frozen=True,
        use_attribute_docstrings=True,
        populate_by_name=True,
    )

    @model_validator(mode="wrap")
    @classmethod
    def _explain_unknown_fields(cls, data: Any, handler: Any) -> Any:
        # pydantic's own message ("Extra inputs are not permitted") does not say what *is*
        # allowed; clinicians mistype keys, so name the allowed ones and the closest match.
        try:
            return handler(data)
        except ValidationError as exc:
            if not isinstance(data, dict) or not any(
                e["type"] == "extra_forbidden" and len(e["loc"]) == 1 for e in exc.errors()
            ):
                raise
            allowed = _field_names(cls)
            details: list[InitErrorDetails] = []
            for err in exc.errors():
                msg = err["msg"]
                kind = err["type"]
                if kind == "extra_forbidden" and len(err["loc"]) == 1:
                    key = str(err["loc"][0])
                    close = difflib.get_close_matches(key, allowed, n=1, cutoff=0.6)
                    hint = f"; did you mean '{close[0]}'?" if close else ""
                    msg = f"unknown field '{key}'{hint} (allowed: {', '.join(allowed)})"
                    kind = "unknown_field"
                details.append(
                    InitErrorDetails(
                        type=PydanticCustomError(kind, msg),
                        loc=err["loc"],
                        input=err.get("input"),
                    )
                )
            raise ValidationError.from_exception_data(exc.title, details) from None
