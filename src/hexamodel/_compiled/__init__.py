"""The C step library for every layer that calls it: :mod:`~hexamodel._compiled.build`
compiles and caches it, :mod:`~hexamodel._compiled.batch` binds the batch core's entry points.

A shared helper of the core (as ``_arrays``): it imports no package of the core, so the
lowest layers may use it, and it compiles nothing until a compiled path is first called.
"""
