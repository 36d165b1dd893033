"""Four-lane float64 arithmetic for the statistics kernel: one LLVM vector instruction per operation.

A lane value (type :data:`LANES`) is an LLVM ``<4 x double>`` register value; every
operation here is one IEEE operation per lane (no fast-math flags, no fused
multiply–add, no reassociation), so a sum written lane-wise rounds exactly as the
same sum written with scalars, term by term in the same order. They exist because
numba compiles with LLVM's SLP vectoriser off and its loop vectoriser declines
loops of 4–10 iterations (measured: the scalar per-step statistics of
:func:`.kernel.step_stats` compiled to scalar code only), while the statistics are
four or eight of the same polynomial computation side by side.

``load4_2d``/``store4_2d`` read and write four consecutive float64 of a C-contiguous
2-D array (row r from column c); the caller keeps them in bounds. ``lanes4`` builds
a lane value from four float64, ``lane`` reads one. The long formulas of the
statistics and the output samples are one intrinsic each
(:func:`dense_coefficients_intrinsic`, :func:`signal_terms_intrinsic`,
:func:`dense_sample_intrinsic`): a type of its own and whole formulas as single
calls keep numba's typing work, and so the JIT compile time, at that of the
scalar code (measured: tuples and one call per operation cost 4 s more).
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic, models, register_model

_F64 = ir.DoubleType()
_VEC = ir.VectorType(_F64, 4)
_I32 = ir.IntType(32)


class Lanes4(types.Type):
    """Four float64 in one LLVM vector register."""

    def __init__(self):
        super().__init__(name="Lanes4(float64)")


LANES = Lanes4()


@register_model(Lanes4)
class _Lanes4Model(models.PrimitiveModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, _VEC)


def _splat(builder, x):
    vec = ir.Constant(_VEC, ir.Undefined)
    for j in range(4):
        vec = builder.insert_element(vec, x, ir.Constant(_I32, j))
    return vec


def _check(*tys):
    for ty in tys:
        if not (ty == LANES or ty == types.float64):
            raise TypeError(f"lanes: operands are Lanes4 or float64, not {ty}")


@intrinsic
def lanes4(typingctx, a, b, c, d):
    """The lane value (a, b, c, d)."""
    _check(a, b, c, d)

    def codegen(context, builder, sig, args):
        vec = ir.Constant(_VEC, ir.Undefined)
        for j in range(4):
            vec = builder.insert_element(vec, args[j], ir.Constant(_I32, j))
        return vec
    return LANES(a, b, c, d), codegen


@intrinsic
def lane(typingctx, v, i):
    """Lane i of v."""
    if v != LANES or not isinstance(i, types.Integer):
        raise TypeError(f"lane: (Lanes4, integer), not ({v}, {i})")

    def codegen(context, builder, sig, args):
        return builder.extract_element(args[0], builder.trunc(args[1], _I32))
    return types.float64(v, i), codegen


def _pointer(context, builder, aryty, ary, idx):
    arr = context.make_array(aryty)(context, builder, value=ary)
    ptr = cgutils.get_item_pointer(context, builder, aryty, arr, idx, wraparound=False)
    return builder.bitcast(ptr, _VEC.as_pointer())


def _check_array(arr, ndim):
    if not (isinstance(arr, types.Array) and arr.dtype == types.float64 and arr.layout == "C" and arr.ndim == ndim):
        raise TypeError(f"lanes: a C-contiguous float64 array of {ndim} dimension(s), not {arr}")


@intrinsic
def load4_2d(typingctx, arr, r, c):
    """arr[r, c:c + 4] of a 2-D array."""
    _check_array(arr, 2)

    def codegen(context, builder, sig, args):
        return builder.load(_pointer(context, builder, sig.args[0], args[0], [args[1], args[2]]), align=8)
    return LANES(arr, r, c), codegen


@intrinsic
def store4_2d(typingctx, arr, r, c, v):
    """arr[r, c:c + 4] = v of a 2-D array."""
    _check_array(arr, 2)
    if v != LANES:
        raise TypeError(f"store4_2d: a Lanes4 value, not {v}")

    def codegen(context, builder, sig, args):
        builder.store(args[3], _pointer(context, builder, sig.args[0], args[0], [args[1], args[2]]), align=8)
        return context.get_dummy_value()
    return types.none(arr, r, c, v), codegen


# --- whole formulas as one intrinsic each: one typed call instead of dozens (JIT compile time) ---

def _const4(x):
    return ir.Constant(_VEC, [float(x)] * 4)


def _emit_dense_coefficients(builder, context, aryty, ary, h, i0, weights):
    """h Σ_s k[s, i0:i0 + 4] W[s, j] for j = 0 … 3 (W = weights, stages with an all-zero row left out)."""
    rows = [s for s in range(weights.shape[0]) if any(weights[s] != 0.0)]
    ks = {s: builder.load(_pointer(context, builder, aryty, ary, [ir.Constant(ir.IntType(64), s), i0]), align=8)
          for s in rows}
    hv = _splat(builder, h)
    out = []
    for j in range(weights.shape[1]):
        acc = _const4(0.0)
        for s in rows:
            acc = builder.fadd(acc, builder.fmul(ks[s], _const4(weights[s, j])))
        out.append(builder.fmul(acc, hv))
    return out


def dense_coefficients_intrinsic(weights):
    """An intrinsic f(h, k_stages, i0) → 4 lane values: the dense-output coefficients of θ^(j+1) of four states.

    ``weights`` (stages × 4, e.g. Shampine's P) are constants of the generated code.
    Per lane the scalar sum ``c = 0.0; c += k[s, i] * W[s, j]`` over the stages in
    order, then ``h * c``.
    """
    def typer(typingctx, h, k_stages, i0):
        _check(h)
        _check_array(k_stages, 2)
        rty = types.UniTuple(LANES, weights.shape[1])

        def codegen(context, builder, sig, args):
            vals = _emit_dense_coefficients(builder, context, sig.args[1], args[1], args[0], args[2], weights)
            return context.make_tuple(builder, sig.return_type, vals)
        return rty(h, k_stages, i0), codegen
    typer.__name__ = "dense_coefficients4"
    return intrinsic(typer)


def signal_terms_intrinsic(hilbert):
    """An intrinsic f(poly, col) → 8 lane values of four polynomial signals (poly[0:5, col:col + 4]).

    Returns a0, a1, min and max of the step ends (p(0) = a0, p(1) = a0 + a1 + … + a4),
    the reach Σ|a_j|, the slope bound 2|a2| + 3|a3| + 4|a4|, ∫₀¹ p = Σ_a a_a H[0, a]
    and ∫₀¹ p² = Σ_a 2 a_a (a_a H[a, a] / 2 + Σ_{b>a} a_b H[a, b]) with H = ``hilbert``,
    each summed in this order from 0.0 (as the scalar loops do).
    """
    n = hilbert.shape[0]

    def typer(typingctx, poly, col):
        _check_array(poly, 2)
        rty = types.UniTuple(LANES, 8)

        def codegen(context, builder, sig, args):
            b = builder
            a = [b.load(_pointer(context, b, sig.args[0], args[0], [ir.Constant(ir.IntType(64), j), args[1]]),
                        align=8) for j in range(n)]
            fabs = cgutils.get_or_insert_function(b.module, ir.FunctionType(_VEC, [_VEC]), "llvm.fabs.v4f64")
            absa = [b.call(fabs, [a[j]]) for j in range(n)]
            v1 = a[0]
            for j in range(1, n):
                v1 = b.fadd(v1, a[j])
            lo = b.select(b.fcmp_ordered("<", v1, a[0]), v1, a[0])
            hi = b.select(b.fcmp_ordered(">", v1, a[0]), v1, a[0])
            reach = absa[1]
            for j in range(2, n):
                reach = b.fadd(reach, absa[j])
            slope = b.fmul(_const4(2.0), absa[2])
            for j in range(3, n):
                slope = b.fadd(slope, b.fmul(_const4(float(j)), absa[j]))
            i1 = _const4(0.0)
            for j in range(n):
                i1 = b.fadd(i1, b.fmul(a[j], _const4(hilbert[0, j])))
            i2 = _const4(0.0)
            for j in range(n):
                acc = b.fmul(b.fmul(_const4(0.5), a[j]), _const4(hilbert[j, j]))
                for m in range(j + 1, n):
                    acc = b.fadd(acc, b.fmul(a[m], _const4(hilbert[j, m])))
                i2 = b.fadd(i2, b.fmul(b.fmul(_const4(2.0), a[j]), acc))
            return context.make_tuple(b, sig.return_type, [a[0], a[1], lo, hi, reach, slope, i1, i2])
        return rty(poly, col), codegen
    typer.__name__ = "signal_terms4"
    return intrinsic(typer)


def dense_sample_intrinsic(weights):
    """An intrinsic f(y, h, k_stages, theta, out, row): the continuous extension at θ into out[row, 0:10].

    ``weights`` (stages × 4, Shampine's P) are constants of the generated code. The
    scalar formula of :func:`.kernel.dense_eval`, four states a lane (0-3, 4-7, 6-9):
    b_s = P[s, 0] θ + P[s, 1] θ² + P[s, 2] θ³ + P[s, 3] θ⁴ (θⁿ⁺¹ = θⁿ·θ), then
    ``acc = 0.0; acc += k[s, i] * b_s`` over the stages and ``y[i] + h * acc``.
    """
    n_st = weights.shape[0]

    def typer(typingctx, y, h, k_stages, theta, out, row):
        _check(h, theta)
        _check_array(y, 1)
        _check_array(k_stages, 2)
        _check_array(out, 2)

        def codegen(context, builder, sig, args):
            b = builder
            y_, h_, k_, th, out_, row_ = args
            q = [th]
            for _ in range(weights.shape[1] - 1):
                q.append(b.fmul(q[-1], th))
            bw = []
            for s in range(n_st):
                acc = b.fmul(ir.Constant(_F64, float(weights[s, 0])), q[0])
                for j in range(1, weights.shape[1]):
                    acc = b.fadd(acc, b.fmul(ir.Constant(_F64, float(weights[s, j])), q[j]))
                bw.append(_splat(b, acc))
            hv = _splat(b, h_)
            i64 = ir.IntType(64)
            for i0 in (0, 4, 6):
                acc = _const4(0.0)
                for s in range(n_st):
                    ks = b.load(_pointer(context, b, sig.args[2], k_, [ir.Constant(i64, s), ir.Constant(i64, i0)]),
                                align=8)
                    acc = b.fadd(acc, b.fmul(ks, bw[s]))
                yv = b.load(_pointer(context, b, sig.args[0], y_, [ir.Constant(i64, i0)]), align=8)
                dst = _pointer(context, b, sig.args[4], out_, [row_, ir.Constant(i64, i0)])
                b.store(b.fadd(yv, b.fmul(hv, acc)), dst, align=8)
            return context.get_dummy_value()
        return types.none(y, h, k_stages, theta, out, row), codegen
    typer.__name__ = "dense_sample"
    return intrinsic(typer)


def _shuffle(builder, a, b, mask):
    return builder.shuffle_vector(a, b, ir.Constant(ir.VectorType(_I32, 4), mask))


def _transpose(builder, r0, r1, r2, r3):
    """Rows → columns of a 4×4 block."""
    t0 = _shuffle(builder, r0, r1, [0, 4, 1, 5])
    t1 = _shuffle(builder, r2, r3, [0, 4, 1, 5])
    t2 = _shuffle(builder, r0, r1, [2, 6, 3, 7])
    t3 = _shuffle(builder, r2, r3, [2, 6, 3, 7])
    return (_shuffle(builder, t0, t1, [0, 1, 4, 5]), _shuffle(builder, t0, t1, [2, 3, 6, 7]),
            _shuffle(builder, t2, t3, [0, 1, 4, 5]), _shuffle(builder, t2, t3, [2, 3, 6, 7]))


@intrinsic
def add_rows4(typingctx, stats, k, c0, lo, hi, i1, i2, h):
    """Four signals' step terms into stats[k, c0:c0 + 16] (per signal min, max, ∫, ∫², adjacent).

    Per signal (min(s_min, lo), max(s_max, hi), s_∫ + h·i1, s_∫² + h·i2), as numba's
    scalar ``min``/``max`` and ``+=``; returns the running min and max before the step,
    a lane per signal.
    """
    _check_array(stats, 2)
    _check(h)
    for v in (lo, hi, i1, i2):
        if v != LANES:
            raise TypeError(f"add_rows4: Lanes4 step terms, not {v}")

    def codegen(context, builder, sig, args):
        b = builder
        st, k_, c_, lo_, hi_, i1_, i2_, h_ = args
        i64 = ir.IntType(64)
        ptrs = [_pointer(context, b, sig.args[0], st, [k_, b.add(c_, ir.Constant(i64, 4 * j))]) for j in range(4)]
        rows = [b.load(ptr, align=8) for ptr in ptrs]
        run_min, run_max, run_int, run_int2 = _transpose(b, *rows)
        new_min = b.select(b.fcmp_ordered("<", lo_, run_min), lo_, run_min)
        new_max = b.select(b.fcmp_ordered(">", hi_, run_max), hi_, run_max)
        hv = _splat(b, h_)
        new_int = b.fadd(run_int, b.fmul(hv, i1_))
        new_int2 = b.fadd(run_int2, b.fmul(hv, i2_))
        for ptr, row in zip(ptrs, _transpose(b, new_min, new_max, new_int, new_int2)):
            b.store(row, ptr, align=8)
        return context.make_tuple(b, sig.return_type, [run_min, run_max])
    return types.UniTuple(LANES, 2)(stats, k, c0, lo, hi, i1, i2, h), codegen


@intrinsic
def search_bits4(typingctx, a0, a1, reach, slope, run_min, run_max):
    """Bit masks (bit l for lane l) of four polynomial signals on a step.

    First: a0 − reach < run_min or a0 + reach > run_max (the step could reach beyond
    the running extremes). Second: |a1| ≤ slope·(1 + 1e−12) (the step may not be
    monotone: p′ = a1 + 2a2 θ + 3a3 θ² + 4a4 θ³ keeps the sign of a1 on [0, 1] if |a1|
    exceeds the rest's bound).
    """
    for v in (a0, a1, reach, slope, run_min, run_max):
        if v != LANES:
            raise TypeError(f"search_bits4: Lanes4 arguments, not {v}")

    def codegen(context, builder, sig, args):
        b = builder
        a0_, a1_, reach_, slope_, mn, mx = args
        out = b.or_(b.fcmp_ordered("<", b.fsub(a0_, reach_), mn), b.fcmp_ordered(">", b.fadd(a0_, reach_), mx))
        fabs = cgutils.get_or_insert_function(b.module, ir.FunctionType(_VEC, [_VEC]), "llvm.fabs.v4f64")
        free = b.fcmp_ordered("<=", b.call(fabs, [a1_]), b.fmul(slope_, _const4(1.0 + 1e-12)))
        i64 = ir.IntType(64)

        def bits(mask):
            return b.zext(b.bitcast(mask, ir.IntType(4)), i64)
        return context.make_tuple(b, sig.return_type, [bits(out), bits(free)])
    return types.UniTuple(types.int64, 2)(a0, a1, reach, slope, run_min, run_max), codegen
