"""Slow, obviously-correct pure-Python twins of the kernels: correctness references.

Nothing here imports what it checks (compile, kernels, sim, agents): only the schema models.
"""
