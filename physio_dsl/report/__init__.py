"""``physio run`` reports (per-plan evaluation, logs, figures, summary and Markdown report) and
``physio progress`` (a patient's progress over their session logs, ``progress*.py``)."""

from __future__ import annotations

from .learned import LearnedPolicy, cached_or_trained
from .plan_run import evaluate_plan
from .run_summary import SCHEMA_VERSION

__all__ = ["SCHEMA_VERSION", "LearnedPolicy", "cached_or_trained", "evaluate_plan"]
