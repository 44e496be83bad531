"""Shared test fixtures: paths to the project and to ``../shared`` benchmark data."""

from pathlib import Path

import pytest

PROJECT = Path(__file__).resolve().parents[1]
SHARED = PROJECT.parent / "shared"
BENCHMARK_MODELS = SHARED / "benchmarks" / "pomdp"


def shared_models(pattern: str = "*") -> list[Path]:
    """Benchmark model files from ``../shared`` (empty when absent)."""
    if not BENCHMARK_MODELS.is_dir():
        return []
    return sorted(p for p in BENCHMARK_MODELS.glob(pattern) if p.suffix.lower() != ".md")


needs_shared = pytest.mark.skipif(
    not BENCHMARK_MODELS.is_dir(),
    reason=f"benchmark models not found at {BENCHMARK_MODELS} (../shared is absent)",
)
