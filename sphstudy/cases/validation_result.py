"""The record a validation case returns (printed by ``sphstudy validate --json``)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field


@dataclass
class ValidationResult:
    name: str
    n: int  # resolution: particles across the characteristic length
    particles: int
    steps: int
    wall_s: float
    metric: str  # what `error` compares, in words
    error: float  # relative error (the case's headline number)
    reference: str  # where the exact solution comes from
    threads: int = 1
    extra: dict = field(default_factory=dict)  # case-specific figures

    def to_dict(self) -> dict:
        d = asdict(self)
        extra = d.pop("extra")
        d.update(extra)
        return d
