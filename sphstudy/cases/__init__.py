"""Validation cases with exact solutions, and (later) the atomizer cases of the paper."""

from .registry import VALIDATION_CASES, run_validation

__all__ = ["VALIDATION_CASES", "run_validation"]
