"""Reading YAML documents safely, validating them and resolving their references."""

from __future__ import annotations

from .bundle import PlanBundle, PolicyBundle, load_plan, load_policy_config, pattern_fits_plan
from .documents import Loaded, display_path, load_document, load_robot
from .lookup import find_patient, find_pattern
from .references import PolicyRef
from .validate import ValidationReport, validate_paths
from .yaml_source import SourceDoc, read_yaml

__all__ = [
    "Loaded",
    "PlanBundle",
    "PolicyBundle",
    "PolicyRef",
    "SourceDoc",
    "ValidationReport",
    "display_path",
    "find_pattern",
    "find_patient",
    "load_document",
    "load_robot",
    "load_plan",
    "load_policy_config",
    "pattern_fits_plan",
    "read_yaml",
    "validate_paths",
]
