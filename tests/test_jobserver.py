"""The job server (coatgear.stages.jobserver): a script job forked from a warm interpreter
behaves as one started cold — same files, log, streams and exit status — and ends with its job."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from coatgear.stages import jobserver

pytestmark = pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the job server forks (Linux)")

STAGES = '''
import os, time
from pathlib import Path
from coatgear.stages.job import logger

def write(path, text):
    Path(path).write_text(text)
    Path("pids.json").write_text(__import__("json").dumps({"pid": os.getpid(), "ppid": os.getppid()}))
    logger.info("  wrote the table")
    print("to stdout", end="")
    return path

def user_error():
    raise ValueError("cases.x.E_GPa=-1: must be positive")

def bug():
    raise KeyError("internal")

def wait(path):
    Path(path).write_text(str(os.getpid()))
    time.sleep(60)
'''


def _client(tmp_path: Path, call: str, env: dict | None = None, popen: bool = False):
    code = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(tmp_path)!r})
        from coatgear.stages.jobserver import script_job
        {call}
        sys.exit(3)  # never reached: script_job ends the process
    """)
    kwargs = dict(cwd=tmp_path, env=env or dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                  text=True)
    if popen:
        return subprocess.Popen([sys.executable, "-c", code], **kwargs)
    return subprocess.run([sys.executable, "-c", code], timeout=120, **kwargs)


@pytest.fixture
def server(tmp_path):
    (tmp_path / "demo_stages.py").write_text(STAGES)
    saved = os.environ.get(jobserver.ENV)
    srv = jobserver.start()
    assert srv is not None and jobserver.ENV in os.environ
    try:
        yield srv
    finally:
        srv.stop()
        if saved is not None:
            os.environ[jobserver.ENV] = saved


def test_a_job_through_the_server_writes_logs_and_streams_as_a_cold_one(server, tmp_path):
    call = "script_job('job.log', 'demo_stages:write', 'out.txt', 'table', title='demo job', facts={'key': 'abc'})"
    out = _client(tmp_path, call)
    assert out.returncode == 0 and out.stdout == "to stdout", (out.stdout, out.stderr)
    assert (tmp_path / "out.txt").read_text() == "table"
    log = (tmp_path / "job.log").read_text().splitlines()
    assert log[0].endswith("demo job") and "  key: abc" in log and "  wrote the table" in log
    assert log[-1].startswith("wall ")
    assert json.loads((tmp_path / "pids.json").read_text())["ppid"] == server.proc.pid  # forked by the server

    # the same job without the server runs in the client's own process, with the same result
    out = _client(tmp_path, call, env={**os.environ, jobserver.DISABLE_ENV: "1"})
    assert out.returncode == 0 and out.stdout == "to stdout"
    assert json.loads((tmp_path / "pids.json").read_text())["ppid"] == os.getpid()
    assert (tmp_path / "job.log").read_text().splitlines()[:-1] == log[:-1]


def test_a_user_error_is_one_line_and_a_bug_keeps_its_traceback(server, tmp_path):
    out = _client(tmp_path, "script_job('a.log', 'demo_stages:user_error', title='stiffness of x')")
    assert out.returncode == 1
    assert out.stderr.strip() == "coatgear: stiffness of x: cases.x.E_GPa=-1: must be positive"
    assert "Traceback" in (tmp_path / "a.log").read_text()
    out = _client(tmp_path, "script_job('b.log', 'demo_stages:bug', title='x')")
    assert out.returncode == 1 and "Traceback" in out.stderr and "KeyError: 'internal'" in out.stderr


def _gone(pid: int, within: float) -> bool:
    deadline = time.time() + within
    while time.time() < deadline:
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return True
        try:  # a zombie of the server's that it has not reaped yet is gone too
            if Path(f"/proc/{pid}/stat").read_text().split(")")[-1].split()[0] == "Z":
                return True
        except OSError:
            return True
        time.sleep(0.05)
    return False


def test_a_killed_job_ends_its_forked_process(server, tmp_path):
    proc = _client(tmp_path, "script_job('w.log', 'demo_stages:wait', 'pid.txt', title='waits')", popen=True)
    deadline = time.time() + 60
    while time.time() < deadline and not (tmp_path / "pid.txt").exists():
        time.sleep(0.05)
    pid = int((tmp_path / "pid.txt").read_text())
    assert pid != proc.pid
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert _gone(pid, 10), "the job's process outlived its cancelled script job"


def test_the_server_stops_with_its_run_and_when_its_parent_ends(tmp_path):
    saved = os.environ.get(jobserver.ENV)
    srv = jobserver.start()
    try:
        folder = srv.folder
        srv.stop()
        assert srv.proc.returncode is not None and not Path(folder).exists()
        assert jobserver.ENV not in os.environ
    finally:
        if saved is not None:
            os.environ[jobserver.ENV] = saved
    code = ("import os; from coatgear.stages import jobserver; s = jobserver.start(); "
            "print(s.proc.pid, flush=True); os._exit(0)")  # its parent ends without stopping it
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert _gone(int(out.stdout), 10), "the server outlived the process that started it"


def test_no_server_for_another_python_environment(server, monkeypatch):
    info = json.loads(os.environ[jobserver.ENV])
    assert jobserver._server_address() == info
    monkeypatch.setenv(jobserver.ENV, json.dumps({**info, "prefix": "/some/conda/env"}))
    assert jobserver._server_address() is None  # e.g. a job in its --sdm conda environment: it runs cold
    monkeypatch.setenv(jobserver.ENV, json.dumps(info))
    monkeypatch.setenv(jobserver.DISABLE_ENV, "1")
    assert jobserver._server_address() is None


def test_arguments_lose_snakemakes_str_and_list_subclasses():
    class IOFile(str):
        pass

    class Namedlist(list):
        pass

    value = jobserver.plain({"a": Namedlist([IOFile("x.parquet")]), "b": (IOFile("y"), 1.5), "c": None})
    assert value == {"a": ["x.parquet"], "b": ("y", 1.5), "c": None}
    assert type(value["a"]) is list and type(value["a"][0]) is str and type(value["b"][0]) is str


def test_a_run_rule_hands_its_job_to_the_server_and_sees_its_failure(server, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    assert jobserver.run_in_server("c.log", "demo_stages:write", "out2.txt", "gathered", title="gather x")
    assert (tmp_path / "out2.txt").read_text() == "gathered"
    assert json.loads((tmp_path / "pids.json").read_text())["ppid"] == server.proc.pid
    with pytest.raises(RuntimeError, match="gather y: the job failed"):
        jobserver.run_in_server("d.log", "demo_stages:user_error", title="gather y")
    monkeypatch.setenv(jobserver.DISABLE_ENV, "1")
    assert not jobserver.run_in_server("e.log", "demo_stages:write", "out3.txt", "x", title="gather z")
    assert not (tmp_path / "out3.txt").exists()  # not run: the caller runs it itself


def test_a_script_adapter_runs_in_this_thread_and_its_stage_in_the_server(server, tmp_path, monkeypatch):
    # what a script job of a local run does in Snakemake's job thread (workflow/rules/common.smk)
    from types import SimpleNamespace

    monkeypatch.chdir(tmp_path)
    monkeypatch.syspath_prepend(str(tmp_path))
    adapter = tmp_path / "adapter.py"
    adapter.write_text("from coatgear.stages.jobserver import script_job\n"
                       "sm = snakemake\n"
                       "script_job(sm.log[0], 'demo_stages:write', sm.output[0], sm.params.text, title='adapter')\n")
    job = SimpleNamespace(log=["a.log"], output=["out4.txt"], params=SimpleNamespace(text="from the adapter"))
    assert jobserver.run_adapter(str(adapter), job)
    assert (tmp_path / "out4.txt").read_text() == "from the adapter"
    assert json.loads((tmp_path / "pids.json").read_text())["ppid"] == server.proc.pid
    assert "wrote the table" in (tmp_path / "a.log").read_text()
    job.params.text = None  # the stage fails: the job's failure is the caller's exception
    with pytest.raises(RuntimeError, match="adapter: the job failed"):
        jobserver.run_adapter(str(adapter), job)
    monkeypatch.setenv(jobserver.DISABLE_ENV, "1")
    job.output = ["out5.txt"]
    assert not jobserver.run_adapter(str(adapter), job)  # no server: Snakemake runs the script itself
    assert not (tmp_path / "out5.txt").exists()
