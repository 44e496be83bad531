"""Heuristic search in belief space with two bounds: the engine, HSVI2 and SARSOP."""
