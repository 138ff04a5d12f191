"""Tests of the Python module mpsquake (sim/python/module.cpp), run by CTest
(python_module, label python) as
    PYTHONPATH=build/release/python /usr/bin/python3 -m pytest tests/python
Each test runs a small scene (the 1D column at D = 4 m, 520 particles, or
the centrifuge case at D = 2.5 m) for a fraction of a second.
"""
import gc
import math
import os
import signal
import subprocess
import sys
import threading
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest

import mpsquake

SRC = Path(os.environ.get("MPSQUAKE_SOURCE_DIR", Path(__file__).resolve().parents[2]))
COLUMN = SRC / "cases" / "column-1d.toml"
CENTRIFUGE = SRC / "cases" / "centrifuge-collapse.toml"
SMALL = {"lattice.D": 4, "run.duration_s": 0.3}
STATE = ("ux", "uy", "theta", "vx", "vy")


def small(**extra):
    return mpsquake.Simulation(COLUMN, threads=1, overrides={**SMALL, **extra})


def bits(sim):
    """The state and the records, as bytes (bitwise comparisons)."""
    p = sim.particles()
    r = sim.receivers()
    return b"".join(p[k].tobytes() for k in STATE) + b"".join(r[k].tobytes() for k in ("t", "acc", "vel", "disp"))


# ---- scenes -----------------------------------------------------------------

def test_load_file_with_overrides():
    s = mpsquake.load_scene(COLUMN, {"lattice.D": 4, "materials[0].damping_percent": 5})
    assert s.D == 4
    assert s.name == "column-1d"
    assert s.overrides == ["lattice.D=4", "materials[0].damping_percent=5"]
    assert mpsquake.load_scene(COLUMN, ["lattice.D=4"]).D == 4
    assert mpsquake.load_scene(str(COLUMN)).D == 2


def test_dict_scene_runs_as_the_file():
    d = tomllib.loads(COLUMN.read_text())
    a = mpsquake.Simulation(mpsquake.scene_from_dict(d, SMALL), threads=1)
    b = small()
    c = mpsquake.Simulation(d, threads=1, overrides=SMALL)
    for s in (a, b, c):
        s.step(40)
    assert bits(a) == bits(b) == bits(c)
    # a float override, and one nested key of the dict changed
    d["lattice"]["D"] = 4.0
    assert mpsquake.scene_from_dict(d).D == 4.0


def test_bad_scene_raises_scene_error_with_the_programs_message(tmp_path):
    with pytest.raises(mpsquake.SceneError) as e:
        mpsquake.load_scene(COLUMN, {"materials[0].poisson": 0.52})
    msg = str(e.value)
    assert isinstance(e.value, ValueError)
    assert "column-1d.toml" in msg and "poisson" in msg and "0.52" in msg
    prog = os.environ.get("MPSQUAKE_PROGRAM")
    if prog:  # the same text as `mpsquake run` prints
        r = subprocess.run([prog, "run", str(COLUMN), "--set", "materials[0].poisson=0.52", "--out",
                            str(tmp_path / "o")], capture_output=True, text=True)
        assert r.returncode != 0 and msg in r.stderr, (msg, r.stderr)
    d = tomllib.loads(COLUMN.read_text())
    del d["run"]["duration_s"]
    with pytest.raises(mpsquake.SceneError, match=r"^<dict>: run.duration_s: "):
        mpsquake.scene_from_dict(d)
    d = tomllib.loads(COLUMN.read_text())
    d["materials"][1]["poisson"] = 0.7  # no line:column of the TOML text written from the dict
    with pytest.raises(mpsquake.SceneError, match=r"^my scene: materials\[1\]\.poisson: expected .* got 0\.7$"):
        mpsquake.scene_from_dict(d, source="my scene")
    with pytest.raises(mpsquake.SceneError, match="lattice.DD"):
        mpsquake.load_scene(COLUMN, {"lattice.DD": 3})
    with pytest.raises(mpsquake.SceneError, match="nowhere.toml"):
        mpsquake.Simulation(tmp_path / "nowhere.toml")
    with pytest.raises(TypeError, match="lattice.D"):
        mpsquake.scene_from_dict({"lattice": {"D": object()}})


# ---- stepping ---------------------------------------------------------------

def test_step_run_until_run():
    s = small()
    assert s.steps == 0 and s.time == 0
    assert s.step(10)
    assert s.steps == 10
    assert s.run_until(0.1)
    assert s.steps == math.ceil(0.1 / s.dt - 1e-9)  # the step grid's, as simulation::run_until
    assert s.time > 0.1 - 1e-9 and s.time - s.dt < 0.1
    n = s.steps
    s.run_until(0.05)  # in the past: nothing
    assert s.steps == n
    assert not s.run()
    assert s.over and s.completed and s.unstable == ""
    assert not s.step(5)
    # the same steps in one call or in many give the same bits
    t = small()
    t.run()
    assert bits(s) == bits(t)


def test_views_are_read_only_and_without_copies():
    s = small()
    s.step(5)
    p = s.particles()
    assert set(p) == {"ux", "uy", "theta", "vx", "vy", "x0", "y0", "id", "material"}
    n = p["ux"].size
    assert n == s.result()["particles"] + s.result()["boundary_particles"] or n > 0
    for k, a in p.items():
        assert not a.flags.owndata and not a.flags.writeable, k
        assert a.base is not None and a.shape == (n,)
    assert p["ux"].dtype == np.float64 and p["id"].dtype == np.int32 and p["x0"].dtype == np.float64
    assert np.shares_memory(s.ux, p["ux"])
    with pytest.raises(ValueError):
        p["ux"][0] = 1.0
    # copies on request: owned, writeable, the same values
    c = s.particles(copy=True)
    for k, a in c.items():
        assert a.flags.owndata and a.flags.writeable and np.array_equal(a, p[k]), k
        assert not np.shares_memory(a, p[k])
    # after a step the state is read again (the old views may point at the
    # other state buffer: the state is double-buffered)
    s.step(1)
    assert not np.array_equal(c["ux"], s.ux)


def test_every_instruction_set_gives_the_same_bits():
    runs = {}
    for k in ("scalar", "best"):
        a = mpsquake.Simulation(COLUMN, threads=1, overrides=SMALL, kernels=k)
        b = mpsquake.Simulation(CENTRIFUGE, threads=1, kernels=k, overrides={
            "lattice.D": 2.5, "run.duration_s": 3.0, "output.snapshot_dt_s": 0})
        a.run(), b.run()
        runs[k] = (bits(a), bits(b), b.result()["kernels"])
    assert runs["scalar"][2] == "scalar"
    assert runs["scalar"][:2] == runs["best"][:2]
    with pytest.raises(ValueError, match="kernels: .*avx9"):
        mpsquake.Simulation(COLUMN, kernels="avx9")


def test_the_arrays_one_by_one_hold_no_dangling_reference():
    # each property is a new view of the same memory, and taking many leaks
    # or drops no reference (a dangling dict item once gave a 'str' back)
    s = small()
    s.step(2)
    n = s.ux.size
    for name in ("ux", "uy", "theta", "vx", "vy", "x0", "y0", "id", "material"):
        dt = s.particles()[name].dtype
        before = sys.getrefcount(dt)
        for _ in range(300):
            a = getattr(s, name)
            assert isinstance(a, np.ndarray) and a.shape == (n,) and a.dtype == dt
            assert np.shares_memory(a, s.particles()[name])
        del a
        gc.collect()
        assert sys.getrefcount(dt) == before, name


def test_float_precision_gives_float32_views():
    s = small(**{"lattice.precision": "float"})
    s.step(3)
    assert s.precision == "float"
    for k in STATE:
        assert getattr(s, k).dtype == np.float32
    assert s.x0.dtype == np.float64


def test_a_view_keeps_the_simulation_alive():
    ux = small().ux
    gc.collect()
    assert ux.size > 0 and np.isfinite(ux).all()


def test_receivers():
    s = small()
    s.run()
    r = s.receivers()
    sc = s.scene
    R = len(sc.receivers)
    S = r["t"].size
    assert r["names"] == sc.receivers
    assert S == round(sc.duration / sc.sample_dt) + 1
    for k in ("acc", "vel", "disp"):
        assert r[k].shape == (S, R, 2) and r[k].flags.owndata
    assert np.allclose(np.diff(r["t"]), sc.sample_dt)
    assert np.abs(r["acc"]).max() > 0
    assert r["at"].shape == (R, 2)


@pytest.mark.skipif(not os.environ.get("MPSQUAKE_PROGRAM"), reason="MPSQUAKE_PROGRAM (the program) not given")
def test_the_records_are_bitwise_the_programs(tmp_path):
    h5py = pytest.importorskip("h5py")
    o = {"lattice.D": 2.5, "run.duration_s": 10.0, "output.snapshot_dt_s": 0}  # failure, contacts, the static stage
    cmd = [os.environ["MPSQUAKE_PROGRAM"], "run", str(CENTRIFUGE), "--out", str(tmp_path / "cli"), "--quiet", "--no-plots"]
    for k, v in o.items():
        cmd += ["--set", f"{k}={v}"]
    subprocess.run(cmd, check=True, capture_output=True)
    s = mpsquake.Simulation(CENTRIFUGE, threads=2, overrides=o)
    s.run()
    r = s.receivers()
    with h5py.File(tmp_path / "cli" / "result.h5") as f:
        for mine, theirs in (("t", "t"), ("acc", "acceleration"), ("vel", "velocity"), ("disp", "displacement")):
            assert np.array_equal(r[mine], f["receivers/" + theirs][()]), mine
    assert r["acc"].shape == (1001, 4, 2)


def test_save_restore_continues_bitwise(tmp_path):
    a = small()
    a.run_until(0.1)
    a.save(tmp_path / "state.bin")
    a.run()
    b = mpsquake.Simulation.restore(tmp_path / "state.bin", threads=1)
    assert b.steps > 0 and not b.over
    b.run()
    assert b.completed and b.steps == a.steps
    assert bits(a) == bits(b)
    (tmp_path / "bad.bin").write_bytes(b"not a state")
    with pytest.raises(RuntimeError, match="bad.bin"):
        mpsquake.Simulation.restore(tmp_path / "bad.bin")


def test_two_simulations_in_two_threads_give_the_bits_of_each_alone():
    scenes = [dict(SMALL), {**SMALL, "materials[0].damping_percent": 2}]
    alone = []
    for o in scenes:
        s = mpsquake.Simulation(COLUMN, threads=1, overrides=o)
        s.run()
        alone.append(bits(s))
    sims = [mpsquake.Simulation(COLUMN, threads=1, overrides=o) for o in scenes]
    th = [threading.Thread(target=s.run) for s in sims]
    for t in th:
        t.start()
    for t in th:
        t.join()
    assert [bits(s) for s in sims] == alone
    assert alone[0] != alone[1]


def test_the_gil_is_released_while_stepping():
    # With a huge switch interval the GIL is never taken from the thread that
    # holds it: while the main thread spins in Python (holding it), the other
    # thread's simulation advances only if its steps run without the GIL.
    s = mpsquake.Simulation(COLUMN, threads=1, overrides={"lattice.D": 2, "run.duration_s": 3})
    old = sys.getswitchinterval()
    t = threading.Thread(target=s.run)
    try:
        t.start()
        time.sleep(0.1)  # wakes up holding the GIL, taken at a chunk's start
        sys.setswitchinterval(1000.0)
        before = s.steps
        t0 = time.monotonic()
        while time.monotonic() - t0 < 0.3:  # pure Python: never releases the GIL
            pass
        advanced = s.steps - before
    finally:
        sys.setswitchinterval(old)
        s.request_stop()
        t.join()
    assert advanced > 0


def test_one_simulation_is_stepped_by_one_thread_at_a_time():
    s = mpsquake.Simulation(COLUMN, threads=1, overrides={"lattice.D": 2, "run.duration_s": 3})
    t = threading.Thread(target=s.run)
    t.start()
    time.sleep(0.1)  # the run takes about 2 s
    with pytest.raises(RuntimeError, match="another thread"):
        s.step(1)
    with pytest.raises(RuntimeError, match="another thread"):
        s.particles()
    s.request_stop()
    t.join()
    assert s.over and not s.completed


def test_ctrl_c_stops_a_run_between_steps_and_it_goes_on():
    s = mpsquake.Simulation(COLUMN, threads=1, overrides={"lattice.D": 2, "run.duration_s": 3})
    assert threading.current_thread() is threading.main_thread()
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        s.run()
    took = time.monotonic() - t0
    timer.join()
    assert not s.over and 0 < s.steps < s.total_steps
    assert took < 2.0  # stopped within a chunk (about 50 ms) of the signal, not at the end
    n = s.steps
    assert s.step(10) and s.steps == n + 10
    # consistent: going on gives the bits of a run never interrupted
    t_end = s.time + 0.05
    s.run_until(t_end)
    ref = mpsquake.Simulation(COLUMN, threads=1, overrides={"lattice.D": 2, "run.duration_s": 3})
    ref.run_until(t_end)
    assert ref.steps == s.steps and bits(ref) == bits(s)


def test_stage_report_of_a_collapse_scene():
    s = mpsquake.Simulation(CENTRIFUGE, threads=1,
                            overrides={"lattice.D": 2.5, "run.duration_s": 7.0, "output.snapshot_dt_s": 0})
    s.run()
    st = s.stages()
    assert s.completed and len(st) >= 1
    assert st[0]["stage"] == 1 and st[0]["amplitude"] == 1 and st[0]["t_end"] == 7
    assert set(st[0]) >= {"slope_top_ux", "broken", "contacts", "collapsed"}
    assert s.result()["static_time"] > 0


def test_ctrl_c_in_the_static_stage_stops_the_run():
    # at D = 0.5 m (5,300 particles) the static stage under gravity takes
    # about 3 s of wall time on the 2-core VM: the signal comes at 0.3 s
    s = mpsquake.Simulation(CENTRIFUGE, threads=1, overrides={"output.snapshot_dt_s": 0})
    timer = threading.Timer(0.3, os.kill, (os.getpid(), signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt, match="static stage"):
        s.step(1)
    timer.join()
    assert time.monotonic() - t0 < 2.0
    assert s.over and not s.completed and s.steps == 0
    assert 0 < s.result()["static_time"] < 1.28
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler  # ours is removed
    assert not s.step(1)


def test_the_stub_and_the_docstrings_cover_the_module():
    import ast
    stub = Path(mpsquake.__file__).with_name("__init__.pyi")
    tree = ast.parse(stub.read_text())
    names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert names == set(mpsquake.__all__) - {"__version__"}
    assert issubclass(mpsquake.SceneError, ValueError) and mpsquake.SceneError.__doc__
    for cls in (n for n in tree.body if isinstance(n, ast.ClassDef) and n.name != "SceneError"):
        stubbed = {f.name for f in cls.body if isinstance(f, ast.FunctionDef)} - {"__init__"}
        public = {k for k in dir(getattr(mpsquake, cls.name)) if not k.startswith("_")}
        assert stubbed == public, cls.name
        for k in public:
            assert getattr(getattr(mpsquake, cls.name), k).__doc__, f"{cls.name}.{k}"
    for f in ("load_scene", "scene_from_dict", "scene_to_toml"):
        assert getattr(mpsquake, f).__doc__
