"""Array views without reference counting, for the integrator's own arrays inside one call.

numba counts references to an array with atomic increments and decrements of its meminfo, at every
call that passes it and at every inlined function's arguments, and prunes them only where a function has
no calls inside branches and one exit. The orbit integrator's right-hand side is not such a function: 42 %
of its time went to these atomics (perf, the constant model). A view whose meminfo is NULL costs a
test and a branch instead (numba's NRT_incref and NRT_decref skip a NULL meminfo). Safe where the view
does not outlive the array it borrows: :func:`.driver.drive` borrows its array arguments (not those
that may be None: numba prunes the branches on them only while they are not reassigned) and its scratch
arrays for the duration of the call, and returns no array. Measured (perf, 400 orbit shootings of the
paper's pair): the atomics fell from 42 % to 11 % of the kernels' samples, and a case's orbit step
(`benchmarks/bench_case_orbit.py`, 105 and 210 GPa) from 0.018–0.022 s to 0.013–0.015 s; results bit-identical.
"""

from numba import types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def borrowed(typingctx, arr):
    """``arr`` itself without its meminfo (None stays None)."""
    if isinstance(arr, types.NoneType):
        return arr(arr), lambda context, builder, signature, args: context.get_dummy_value()
    if not isinstance(arr, types.Array):
        return None

    def codegen(context, builder, signature, args):
        src = context.make_array(arr)(context, builder, value=args[0])
        out = context.make_array(arr)(context, builder)
        for name in ("parent", "nitems", "itemsize", "data", "shape", "strides"):
            setattr(out, name, getattr(src, name))
        out.meminfo = cgutils.get_null_value(out.meminfo.type)
        return out._getvalue()

    return arr(arr), codegen
