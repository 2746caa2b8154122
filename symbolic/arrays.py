"""Calling a CasADi Function on numpy arrays without the copy through ``DM``.

A plain call converts every numpy input to a ``DM`` element by element and every output
back, which for the large inputs of a mapped function (tables at a thousand lengths) costs
far more than the evaluation. :func:`call` hands CasADi the arrays' memory instead
(``Function.buffer``): CasADi's column-major matrix r x c is the C-ordered array c x r."""

from __future__ import annotations

import functools

import casadi as ca
import numpy as np

__all__ = ["call", "mapped"]


@functools.lru_cache(maxsize=64)
def mapped(function: ca.Function, count: int) -> ca.Function:
    """``function.map(count)``, built once per function and count (building a map of a large
    function costs more than evaluating it)."""
    return function.map(count)


def call(function: ca.Function, *inputs: np.ndarray) -> list[np.ndarray]:
    """The outputs of ``function`` at ``inputs`` (each of its input's shape, or a vector
    or scalar to broadcast along the columns), as numpy arrays of its outputs' shapes.
    Every output must be dense."""
    arguments = []
    for i, value in enumerate(inputs):
        rows, cols = function.size_in(i)
        value = np.asarray(value, dtype=float)
        if value.size == rows and cols > 1:
            value = np.repeat(value.reshape(rows, 1), cols, axis=1)
        if value.size != rows * cols:
            raise ValueError(
                f"{function.name()} input {function.name_in(i)}: {value.shape}, not {rows} x {cols}"
            )
        arguments.append(np.ascontiguousarray(value.reshape(rows, cols).T))
    outputs = []
    for i in range(function.n_out()):
        if not function.sparsity_out(i).is_dense():
            raise ValueError(f"{function.name()} output {function.name_out(i)} is not dense")
        rows, cols = function.size_out(i)
        outputs.append(np.empty((cols, rows)))
    buffer, evaluate = function.buffer()
    for i, value in enumerate(arguments):
        buffer.set_arg(i, memoryview(value))
    for i, value in enumerate(outputs):
        buffer.set_res(i, memoryview(value))
    evaluate()
    return [value.T for value in outputs]
