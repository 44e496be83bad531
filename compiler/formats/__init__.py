"""Exchange formats: one module or subpackage per format, its reader and writer side by side.

Formats import only the IR (:mod:`compiler.ir`), :mod:`compiler.errors` and
:mod:`compiler.atomic`; :mod:`compiler.io` maps file extensions to them.
"""
