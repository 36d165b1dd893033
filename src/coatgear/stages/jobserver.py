"""Script jobs forked from one warm interpreter instead of each starting cold.

A ``snakemake -j2 all`` runs about twenty script jobs. Started cold, each pays the
interpreter, numpy, pandas and pyarrow, and then numba (with its compiler's registries)
or matplotlib: 1–2.5 CPU-s before its own work, most of the cold run's CPU outside the
kernels' compile. With the fork server the Snakefile starts for a local run (its
``onstart``), a job is instead forked from a server process that has already imported
what jobs of its stage imported before; the job still runs in a process of its own, in
the job's working directory, environment and standard streams, and calls the same stage
function as before: outputs, logs and exit codes are the same, byte for byte.

- **Client** (:func:`script_job`, what every ``workflow/scripts/*.py`` adapter calls): if
  ``$COATGEAR_JOB_SERVER`` names a server of this same Python environment and host, send it
  the stage (``"module:function"``), its arguments and this process's stdin, stdout and
  stderr, wait for the job's exit status and end with it. Otherwise (no server: a cluster
  node, ``--sdm conda``, a job started by hand) run the stage here, as
  :func:`coatgear.stages.job.run_script_job`.
- **Server** (:func:`serve`, a child of the Snakemake process): for each request, import
  what the stage's module imports (read from its source), what the stage is known to import
  deeper down (:data:`HINTS`) and what the stage's previous job imported, so a job rarely
  imports anything itself and the server imports each module once; then fork. The child runs
  the stage with :func:`coatgear.stages.job.run_job` in the client's streams, directory and
  environment, sends the client its exit status and the server what it imported. A child
  whose client ends (the job cancelled or killed) ends with everything it started. The server
  ends when the Snakemake process that started it stops it (``onsuccess``/``onerror``) or ends.
- ``run:`` rules (the gathers) hand their stage to the server the same way from a thread of
  the Snakemake process (:func:`run_in_server`), so that process never imports the tables'
  libraries.

Every child is reaped by the server and the server by Snakemake, so their CPU time is in
Snakemake's (and ``benchmarks/bench_workflow.py``'s) count. No module here shapes an
output, and no stage module imports this one, so it is in no stage's code hash.
"""

from __future__ import annotations

import json
import os
import socket
import struct
import sys
import threading

ENV = "COATGEAR_JOB_SERVER"
DISABLE_ENV = "COATGEAR_NO_JOB_SERVER"  # set (non-empty) to run every script job in its own cold process
# what Snakemake sets for a job of `threads: 1` (every coatgear rule), for the server and so every job
THREAD_ENV = ("OMP_NUM_THREADS", "GOTO_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS",
              "VECLIB_MAXIMUM_THREADS", "NUMEXPR_NUM_THREADS")
_HEADER = struct.Struct("!I")
_STATUS = struct.Struct("!i")


# --------------------------------------------------------------------------- client
def resolve(ref: str):
    """The function a ``"package.module:function"`` reference names."""
    import importlib

    module, _, name = ref.partition(":")
    return getattr(importlib.import_module(module), name)


def plain(value):
    """*value* with Snakemake's str and list subclasses (file names, named lists) as str, list, dict.

    So a job's arguments unpickle without Snakemake, and a stage sees the same values in or
    out of the server.
    """
    if isinstance(value, str):
        return str(value)
    if isinstance(value, dict):
        return {plain(k): plain(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return tuple(plain(v) for v in value)
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def script_job(log_path, fn_ref: str, *args, title: str, facts: dict | None = None, **kwargs):
    """Run the stage *fn_ref* (``"module:function"``) as this script job, then end the process.

    Through the job server when one serves this environment, else here (as
    :func:`coatgear.stages.job.run_script_job`); the exit status is the job's either way.
    """
    capture = getattr(_ADAPTER, "capture", None)
    if capture is not None:  # an adapter run in the Snakemake process (run_adapter): its stage is the server's
        capture.append((log_path, fn_ref, args, dict(kwargs, title=title, facts=facts)))
        return
    log_path, args, kwargs, facts = str(log_path), plain(args), plain(kwargs), plain(facts)
    status = _submit({"fn": fn_ref, "log": log_path, "args": args, "kwargs": kwargs, "title": title,
                      "facts": facts})
    if status is None:
        from .job import run_script_job

        run_script_job(log_path, resolve(fn_ref), *args, title=title, facts=facts, **kwargs)
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)


def run_in_server(log_path, fn_ref: str, *args, title: str, facts: dict | None = None, _env: dict | None = None,
                  **kwargs) -> bool:
    """Run the stage *fn_ref* as a job forked from the server, for a caller that must not end (a ``run:`` rule).

    True once the job has succeeded there; False if no server serves this process (run it
    yourself); a failed job raises :class:`RuntimeError` (its message went to stderr, its
    detail to its log).
    """
    status = _submit({"fn": fn_ref, "log": str(log_path), "args": plain(args), "kwargs": plain(kwargs),
                      "title": title, "facts": plain(facts)}, _env)
    if status is None:
        return False
    if status != 0:
        raise RuntimeError(f"{title}: the job failed (exit status {status}); its log: {log_path}")
    return True


_ADAPTER = threading.local()


def run_adapter(path: str, snakemake, threads: int = 1, tmpdir: str | None = None) -> bool:
    """Run the ``workflow/scripts`` adapter at *path* in this thread, its stage forked from the server.

    What a ``script:`` job of a local run does instead of starting an interpreter for the
    adapter (``workflow/rules/common.smk``): the adapter's code runs here, with *snakemake*
    (the job's input, output, params, wildcards and log) in place of the object Snakemake
    would pickle for it, up to its :func:`script_job` call, whose stage then runs as
    :func:`run_in_server` runs it, with the thread variables Snakemake sets for a script job
    of *threads* threads (and its ``tmpdir`` resource). True once the job has succeeded; False if no server serves this
    process (then run the script as Snakemake would); a failed job raises RuntimeError.
    """
    if _server_address() is None:
        return False
    with open(path, encoding="utf-8") as source:
        code = compile(source.read(), path, "exec")
    calls: list = []
    _ADAPTER.capture = calls
    try:
        exec(code, {"__name__": "__coatgear_adapter__", "__file__": path, "snakemake": snakemake})
    finally:
        _ADAPTER.capture = None
    if len(calls) != 1:
        raise RuntimeError(f"{path}: an adapter calls script_job once (here {len(calls)} times)")
    log_path, fn_ref, args, kwargs = calls[0]
    env = {k: str(threads) for k in THREAD_ENV}
    if tmpdir:
        env.update({k: str(tmpdir) for k in ("TMPDIR", "TMP", "TEMPDIR", "TEMP")})
    return run_in_server(log_path, fn_ref, *args, _env=env, **kwargs)


def _server_address() -> dict | None:
    text = os.environ.get(ENV)
    if not text or os.environ.get(DISABLE_ENV):
        return None
    try:
        info = json.loads(text)
    except ValueError:
        return None
    same = (info.get("host") == socket.gethostname() and info.get("prefix") == sys.prefix
            and info.get("executable") == sys.executable)
    return info if same else None


def _submit(request: dict, env: dict | None = None) -> int | None:
    """The job's exit status from the server, or None if no server took it (then run it here)."""
    import pickle

    info = _server_address()
    if info is None or not hasattr(socket, "send_fds"):
        return None
    fds = [fd for fd in (0, 1, 2) if _is_open(fd)]
    request = {**request, "cwd": os.getcwd(), "env": {**os.environ, **(env or {})}, "path": list(sys.path),
               "fds": [fd for fd in (0, 1, 2) if fd in fds]}
    try:
        payload = pickle.dumps(request, protocol=pickle.HIGHEST_PROTOCOL)
    except Exception:  # an argument that does not pickle: run here
        return None
    header = json.dumps({"fn": request["fn"], "size": len(payload)}).encode()
    sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    try:
        sock.settimeout(30)
        sock.connect(info["socket"])
        socket.send_fds(sock, [_HEADER.pack(len(header)) + header], fds)
        sock.sendall(payload)
        sock.settimeout(None)
    except OSError:
        sock.close()
        return None
    # from here on the job is the server's: wait for its status
    data = b""
    try:
        while len(data) < _STATUS.size:
            chunk = sock.recv(_STATUS.size - len(data))
            if not chunk:
                break
            data += chunk
    except OSError:
        pass
    if len(data) < _STATUS.size:
        sys.stderr.write(f"coatgear: {request['title']}: the job server's process for this job ended "
                         "without an exit status\n")
        return 1
    return _STATUS.unpack(data)[0]


def _is_open(fd: int) -> bool:
    try:
        os.fstat(fd)
        return True
    except OSError:
        return False


# --------------------------------------------------------------------------- server side
class JobServer:
    """The server process as the Snakemake process holds it (:func:`start`, :meth:`stop`)."""

    def __init__(self, proc, folder: str, stop_fd: int):
        self.proc, self.folder, self.stop_fd = proc, folder, stop_fd

    def stop(self, timeout: float = 30.0) -> None:
        """End the server (it reaps its jobs first) and wait for it, so its CPU time is counted."""
        import shutil
        import subprocess

        if self.stop_fd >= 0:  # end of file on the server's pipe: it stops at once
            os.close(self.stop_fd)
            self.stop_fd = -1
        try:
            self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.environ.pop(ENV, None)
        shutil.rmtree(self.folder, ignore_errors=True)


def start() -> JobServer | None:
    """Start a server for this process's script jobs and announce it in ``$COATGEAR_JOB_SERVER``.

    None (and nothing started) where forking is not the platform's way or it is switched off
    with ``$COATGEAR_NO_JOB_SERVER``. The listening socket is bound here, in a private
    folder, so a job that starts before the server has finished starting just waits. The
    server stops when the pipe to it closes: :meth:`JobServer.stop`, or this process's end.
    """
    import atexit
    import subprocess
    import tempfile

    if os.environ.get(DISABLE_ENV) or not sys.platform.startswith("linux") or not hasattr(socket, "send_fds"):
        return None
    folder = tempfile.mkdtemp(prefix="coatgear-jobs-")
    path = os.path.join(folder, "socket")
    listener = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    listener.bind(path)
    listener.listen(64)
    stop_r, stop_w = os.pipe()
    os.set_inheritable(stop_w, False)
    env = {**os.environ, **{k: "1" for k in THREAD_ENV}}
    env.pop(ENV, None)
    proc = subprocess.Popen([sys.executable, "-m", "coatgear.stages.jobserver", str(listener.fileno()),
                             str(stop_r)], env=env, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                            pass_fds=[listener.fileno(), stop_r])
    listener.close()
    os.close(stop_r)
    os.environ[ENV] = json.dumps({"socket": path, "host": socket.gethostname(), "prefix": sys.prefix,
                                  "executable": sys.executable, "pid": proc.pid})
    server = JobServer(proc, folder, stop_w)
    atexit.register(server.stop)
    return server


class _Child:
    def __init__(self, fn: str, report: int):
        self.fn, self.report, self.data = fn, report, bytearray()


def serve(listen_fd: int, stop_fd: int) -> None:
    """The server's loop: fork a child per request until the pipe from its starter closes."""
    import select
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is Snakemake's to handle; it then stops us
    listener = socket.socket(fileno=listen_fd)
    learned: dict[str, list[str]] = {}  # stage ("module:function") -> modules its last job imported
    children: dict[int, _Child] = {}
    while True:
        reports = {c.report: c for c in children.values() if c.report >= 0}
        ready, _, _ = select.select([stop_fd, listener, *reports], [], [], 1.0)
        if stop_fd in ready:  # stopped, or the starter has ended
            break
        for fd in ready:
            if fd in reports:
                _drain(reports[fd], learned)
        _reap(children, learned, block=False)
        if listener in ready:
            try:
                conn, _ = listener.accept()
            except OSError:
                continue
            try:
                _accept(conn, listener, stop_fd, children, learned)
            except Exception as exc:  # a request that could not be read: its client falls back or fails
                sys.stderr.write(f"coatgear: job server: request refused: {exc!r}\n")
            finally:
                conn.close()
    listener.close()
    _stop_children(children, learned)


def _accept(conn: socket.socket, listener: socket.socket, stop_fd: int, children: dict, learned: dict) -> None:
    conn.settimeout(10)
    data, fds, _, _ = socket.recv_fds(conn, 65536, 3)
    try:
        while len(data) < _HEADER.size or len(data) < _HEADER.size + _HEADER.unpack_from(data)[0]:
            chunk = conn.recv(65536)
            if not chunk:
                raise ConnectionError("the client left before its request was read")
            data += chunk
        size = _HEADER.unpack_from(data)[0]
        header = json.loads(data[_HEADER.size:_HEADER.size + size])
        rest = data[_HEADER.size + size:]
        fn = header["fn"]  # "module:function": the stage
        module = fn.partition(":")[0]
        _preload(_static_imports(module) + list(HINTS.get(fn, ())) + learned.get(fn, []))
        if fn in KERNEL_STAGES:
            _load_kernels()
        report_r, report_w = os.pipe()
        pid = os.fork()
        if pid == 0:  # the job
            code = 70
            try:
                others = [listener.fileno(), stop_fd, report_r] + [c.report for c in children.values()
                                                                     if c.report >= 0]
                code = _child(conn, fds, report_w, others, header, rest)
            finally:
                os._exit(code)
        os.close(report_w)
        children[pid] = _Child(fn, report_r)
    finally:
        for fd in fds:
            os.close(fd)


def _drain(child: _Child, learned: dict) -> None:
    """Read a job's report of the modules it imported; at its end, keep them for the stage's next job."""
    chunk = os.read(child.report, 65536)
    if chunk:
        child.data += chunk
        return
    os.close(child.report)
    child.report = -1
    try:
        if child.data:
            learned[child.fn] = json.loads(bytes(child.data))
    except ValueError:
        pass


def _reap(children: dict, learned: dict, block: bool) -> None:
    while children:
        try:
            pid, _ = os.waitpid(-1, 0 if block else os.WNOHANG)
        except ChildProcessError:
            children.clear()
            return
        if pid == 0:
            return
        child = children.pop(pid, None)
        while child is not None and child.report >= 0:  # what it wrote before it ended
            _drain(child, learned)
        if block:
            return


def _stop_children(children: dict, learned: dict) -> None:
    """Reap the jobs still running (none after a successful run); kill them if they do not end soon."""
    import signal
    import time

    for child in children.values():  # no more reports: a job still writing one gets a broken pipe
        if child.report >= 0:
            os.close(child.report)
            child.report = -1
    deadline = time.monotonic() + 5.0
    while children and time.monotonic() < deadline:
        _reap(children, learned, block=False)
        if children:
            time.sleep(0.02)
    for pid in list(children):
        try:
            os.killpg(pid, signal.SIGKILL)
        except OSError:
            pass
    while children:
        _reap(children, learned, block=True)


_NUMBA_READY = []
_STATIC: dict[str, list[str]] = {}
#: What a stage's jobs import deeper down, on first use (a library's function-level import, a
#: matplotlib backend at the first save), beyond its module's own imports: imported before the
#: stage's first job, so neither that job nor the server imports them twice. A hint only: a
#: name no longer used costs the server one import, a missing one the stage's first job its own.
_FIGURE_SAVES = ("matplotlib.backends.backend_svg", "PIL.PngImagePlugin", "matplotlib._mathtext")
HINTS = {
    "coatgear.stages.stiffness:run_stiffness": ("scipy.special",),
    "coatgear.stages.analysis:run_analysis": ("scipy.optimize",),
    "coatgear.stages.figures:run_case_figures": ("scipy.interpolate", *_FIGURE_SAVES),
    "coatgear.stages.figures:run_sweep_figures": _FIGURE_SAVES,
    "coatgear.stages.continuation_figures:run_figures": _FIGURE_SAVES,
}


#: The stages whose jobs run the numba kernels, each after the warm-up job has compiled them into
#: the cache: before the first of their jobs the server loads the kernels from it (0.1-0.3 CPU-s),
#: so that no job loads them again: each is forked with them in memory.
KERNEL_STAGES = {"coatgear.stages.dynamics:run_dynamics", "coatgear.stages.analysis:run_analysis",
                 "coatgear.stages.sweep:run_batch"}
_KERNELS_LOADED = []


def _load_kernels() -> None:
    """Load the main and the orbit kernel from the numba cache into the server, once; never compile them here.

    They are loaded by running the warm-up's small system (coatgear.stages.dynamics), whose calls
    have the jobs' types, only if the cache holds a compiled driver (else each job loads or
    compiles what it needs, as without the server). A failure leaves that to the jobs too.
    """
    import contextlib
    import glob
    import warnings

    if _KERNELS_LOADED:
        return
    _KERNELS_LOADED.append(True)
    try:
        from numba.core.config import CACHE_DIR

        if not CACHE_DIR or not glob.glob(os.path.join(glob.escape(CACHE_DIR), "**", "driver.drive-*.nbi"),
                                          recursive=True):
            return
        with open(os.devnull, "w") as quiet, contextlib.redirect_stdout(quiet), contextlib.redirect_stderr(quiet), \
                warnings.catch_warnings():
            warnings.simplefilter("ignore")
            from coatgear.dynamics import SolverSettings, simulate
            from coatgear.stages.dynamics import _warm_up_system, warm_orbit_kernel

            geom, table = _warm_up_system()
            simulate(table, geom, solver=SolverSettings(span_mesh_periods=4, samples_per_mesh_period=16),
                     case="warm-up")
            warm_orbit_kernel()
    except Exception:
        pass


def _static_imports(module: str) -> list[str]:
    """*module* and every module its source imports, in any function too (from its syntax tree).

    A stage imports its libraries inside its functions, so a job loads only what it runs; the
    server imports them before forking the stage's first job, so that job does not import
    them itself and the server does not import them a second time for the next one.
    """
    if module not in _STATIC:
        import ast
        import importlib.util

        found = [module]
        try:
            spec = importlib.util.find_spec(module)
            with open(spec.origin, "rb") as source:
                tree = ast.parse(source.read())
        except Exception:
            tree = None
        package = module.rpartition(".")[0]
        for node in ast.walk(tree) if tree is not None else ():
            if isinstance(node, ast.Import):
                found += [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom) and node.module != "__future__":
                if node.level:
                    base = package.rsplit(".", node.level - 1)[0] if node.level > 1 else package
                    target = f"{base}.{node.module}" if node.module else base
                else:
                    target = node.module
                found.append(target)
                found += [f"{target}.{a.name}" for a in node.names if a.name != "*"]  # submodules among them
        _STATIC[module] = list(dict.fromkeys(found))
    return _STATIC[module]


def _preload(modules) -> None:
    """Import, in the server, what a stage's jobs import: its own imports and its last job's."""
    import contextlib
    import importlib
    import importlib.util
    import warnings

    missing = [m for m in modules if m not in sys.modules]
    if not missing:
        return
    with open(os.devnull, "w") as quiet, contextlib.redirect_stdout(quiet), contextlib.redirect_stderr(quiet), \
            warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for name in missing:
            if name in sys.modules:
                continue
            try:
                if importlib.util.find_spec(name) is not None:  # a name imported from a module: no module
                    importlib.import_module(name)
            except BaseException:  # a module that imports only in its job's context: the job imports it
                pass
        if "numba.core.registry" in sys.modules and not _NUMBA_READY:
            # what numba's first compile or cache load of a process does: its target's registries
            try:
                from numba.core.registry import cpu_target

                cpu_target.typing_context.refresh()
                cpu_target.target_context.refresh()
                _NUMBA_READY.append(True)
            except Exception:
                pass


def _child(conn: socket.socket, fds: list[int], report_w: int, others: list[int], header: dict,
           rest: bytes) -> int:
    """Run one job in the forked process; its exit status."""
    import pickle
    import signal
    import tempfile
    import threading

    os.setpgid(0, 0)  # its own group: the watchdog ends the job and everything it started
    signal.signal(signal.SIGINT, signal.default_int_handler)
    for fd in others:
        os.close(fd)
    before = set(sys.modules)
    conn.settimeout(None)
    data = bytearray(rest)
    while len(data) < header["size"]:
        chunk = conn.recv(max(65536, header["size"] - len(data)))
        if not chunk:
            return 1  # the client left before sending its job
        data += chunk
    req = pickle.loads(bytes(data))
    for target, fd in zip(req["fds"], fds):
        os.dup2(fd, target)
        os.close(fd)
    os.chdir(req["cwd"])
    os.environ.clear()
    os.environ.update(req["env"])
    sys.path[:] = req["path"]
    tempfile.tempdir = None
    done = threading.Event()

    def watchdog():  # the client never sends more: end of file means it has gone (cancelled, killed)
        try:
            while conn.recv(1):
                pass
        except OSError:
            pass
        if not done.is_set():
            os.killpg(0, signal.SIGKILL)

    threading.Thread(target=watchdog, daemon=True).start()
    code = _run(req)
    done.set()
    try:  # the job has ended: its client first, then what it imported, for the server
        conn.sendall(_STATUS.pack(code))
    except OSError:
        pass
    try:
        report = json.dumps([m for m in list(sys.modules) if m not in before and not m.startswith("__")])
        view = memoryview(report.encode())
        while view:
            view = view[os.write(report_w, view):]
        os.close(report_w)
    except OSError:  # the server stopped reading: it is stopping
        pass
    return code


def _run(req: dict) -> int:
    """:func:`coatgear.stages.job.run_job` as a script job runs it; the exit status a script's would be."""
    import logging
    import traceback

    try:
        from .job import run_job

        run_job(req["log"], resolve(req["fn"]), *req["args"], title=req["title"], facts=req["facts"],
                **req["kwargs"])
        code = 0
    except SystemExit as exc:
        if exc.code is None or isinstance(exc.code, int):
            code = exc.code or 0
        else:
            sys.stderr.write(f"{exc.code}\n")
            code = 1
    except BaseException:
        traceback.print_exc()
        code = 1
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    return code


if __name__ == "__main__":
    serve(int(sys.argv[1]), int(sys.argv[2]))
    # its jobs are reaped: the interpreter's teardown of what the server imported (numba and its
    # compiled kernels, pandas, pyarrow, matplotlib) would cost CPU time and delay the end of the run
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)
