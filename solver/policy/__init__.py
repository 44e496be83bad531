"""Policies: the ``Policy`` protocol, alpha-vector policies, and their files.

>>> from solver.policy import AlphaVectorPolicy, Policy
"""

from solver.policy.alpha import AlphaVectorPolicy, BoundsHistory, Policy

__all__ = ["AlphaVectorPolicy", "BoundsHistory", "Policy"]
