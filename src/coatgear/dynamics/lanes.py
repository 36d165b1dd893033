"""Four-lane float64 arithmetic for the statistics kernel: one LLVM vector instruction per operation.

A lane value is a numba ``UniTuple(float64, 4)``; each function below is one
IEEE operation per lane (no fast-math flags, no fused multiply–add, no
reassociation), so a sum written lane-wise rounds exactly as the same sum
written with scalars. They exist because numba compiles with LLVM's SLP
vectoriser off and its loop vectoriser declines loops of 4–10 iterations
(measured: the scalar per-step statistics of :func:`.kernel.step_stats` compile
to scalar code only), while the statistics are four or eight of the same
polynomial computation side by side.

``load4``/``store4`` read and write four consecutive float64 of a C-contiguous
array (1-D: from index i; 2-D: row r from column c); the caller keeps them in
bounds. ``add4``, ``sub4``, ``mul4`` take two lane values or a lane value and a
float64 (broadcast to every lane); ``min4``/``max4`` are numba's ``min``/``max``
lane by lane (``b if b < a else a``, ``b if b > a else a``).
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

LANES = types.UniTuple(types.float64, 4)
_F64 = ir.DoubleType()
_VEC = ir.VectorType(_F64, 4)
_I32 = ir.IntType(32)


def _to_vec(builder, tup):
    vec = ir.Constant(_VEC, ir.Undefined)
    for j in range(4):
        vec = builder.insert_element(vec, builder.extract_value(tup, j), ir.Constant(_I32, j))
    return vec


def _splat(builder, x):
    vec = ir.Constant(_VEC, ir.Undefined)
    for j in range(4):
        vec = builder.insert_element(vec, x, ir.Constant(_I32, j))
    return vec


def _operand(builder, ty, value):
    return _to_vec(builder, value) if isinstance(ty, types.UniTuple) else _splat(builder, value)


def _from_vec(builder, context, vec):
    tup = ir.Constant(context.get_value_type(LANES), ir.Undefined)
    for j in range(4):
        tup = builder.insert_value(tup, builder.extract_element(vec, ir.Constant(_I32, j)), j)
    return tup


def _check(*tys):
    for ty in tys:
        if not (ty == LANES or ty == types.float64):
            raise TypeError(f"lanes: operands are UniTuple(float64, 4) or float64, not {ty}")


def _binary(op):
    def typer(typingctx, a, b):
        _check(a, b)

        def codegen(context, builder, sig, args):
            x = _operand(builder, sig.args[0], args[0])
            y = _operand(builder, sig.args[1], args[1])
            return _from_vec(builder, context, getattr(builder, op)(x, y))
        return LANES(a, b), codegen
    typer.__name__ = op
    return intrinsic(typer)


add4 = _binary("fadd")
sub4 = _binary("fsub")
mul4 = _binary("fmul")


def _select(pred):
    def typer(typingctx, a, b):
        _check(a, b)

        def codegen(context, builder, sig, args):
            x = _operand(builder, sig.args[0], args[0])
            y = _operand(builder, sig.args[1], args[1])
            return _from_vec(builder, context, builder.select(builder.fcmp_ordered(pred, y, x), y, x))
        return LANES(a, b), codegen
    return intrinsic(typer)


min4 = _select("<")
max4 = _select(">")


@intrinsic
def abs4(typingctx, a):
    """|a| lane by lane (llvm.fabs, as numba's abs of a float)."""
    _check(a)

    def codegen(context, builder, sig, args):
        fabs = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC]), "llvm.fabs.v4f64")
        return _from_vec(builder, context, builder.call(fabs, [_to_vec(builder, args[0])]))
    return LANES(a), codegen


def _pointer(context, builder, aryty, ary, idx):
    arr = context.make_array(aryty)(context, builder, value=ary)
    ptr = cgutils.get_item_pointer(context, builder, aryty, arr, idx, wraparound=False)
    return builder.bitcast(ptr, _VEC.as_pointer())


def _check_array(arr, nidx):
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.layout == "C" and arr.ndim == nidx):
        raise TypeError(f"lanes: a C-contiguous float64 array of {nidx} dimension(s), not {arr}")


@intrinsic
def load4(typingctx, arr, i):
    """arr[i:i + 4] of a 1-D array."""
    _check_array(arr, 1)

    def codegen(context, builder, sig, args):
        ptr = _pointer(context, builder, sig.args[0], args[0], [args[1]])
        return _from_vec(builder, context, builder.load(ptr, align=8))
    return LANES(arr, i), codegen


@intrinsic
def load4_2d(typingctx, arr, r, c):
    """arr[r, c:c + 4] of a 2-D array."""
    _check_array(arr, 2)

    def codegen(context, builder, sig, args):
        ptr = _pointer(context, builder, sig.args[0], args[0], [args[1], args[2]])
        return _from_vec(builder, context, builder.load(ptr, align=8))
    return LANES(arr, r, c), codegen


@intrinsic
def store4_2d(typingctx, arr, r, c, v):
    """arr[r, c:c + 4] = v of a 2-D array."""
    _check_array(arr, 2)
    _check(v)

    def codegen(context, builder, sig, args):
        ptr = _pointer(context, builder, sig.args[0], args[0], [args[1], args[2]])
        builder.store(_to_vec(builder, args[3]), ptr, align=8)
        return context.get_dummy_value()
    return types.none(arr, r, c, v), codegen
