"""The lower tier: parameterised matrix functions (ops) written into sparse T, O and R.

An :class:`~compiler.lower.op.Op` is one ``function(table, k, m, n)`` call of seed 002 IV.F;
:func:`~compiler.lower.op.check_op` is the one check of an op;
:func:`~compiler.lower.build.compile_ops` applies a list of them to build a
:class:`~compiler.ir.model.Model`. See ``docs/lower-tier.md``.
"""

from compiler.lower.build import (
    FUNCTIONS,
    TraceStep,
    apply_ops,
    compile_ops,
    format_trace,
    initial_belief,
    trace_entry,
)
from compiler.lower.op import SIGNATURES, TABLES, Op, OpError, check_op

__all__ = [
    "FUNCTIONS",
    "SIGNATURES",
    "TABLES",
    "Op",
    "OpError",
    "TraceStep",
    "apply_ops",
    "check_op",
    "compile_ops",
    "format_trace",
    "initial_belief",
    "trace_entry",
]
