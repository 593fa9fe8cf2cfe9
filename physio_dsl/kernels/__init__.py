"""numba building blocks of the patient model: arrays in, arrays out; no Python objects.

The set step and its drivers are in :mod:`.session_template`, which
:mod:`physio_dsl.compile.codegen` specialises per model (a model's ``kernels()``). Import
this package only where simulation happens: it loads numba.
"""
