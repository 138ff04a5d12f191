"""Campaigns and calibration from Python (mpsquake.campaign, campaign_samples,
calibrate): the same store as the program, resumable, read with sqlite3."""
import os
import shutil
import sqlite3
import subprocess

import pytest

import mpsquake

SRC = os.environ.get("MPSQUAKE_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
PROGRAM = os.environ.get("MPSQUAKE_PROGRAM")

CAMPAIGN = """[campaign]
scene = "{src}/tests/data/block.toml"
[[parameters]]
key = "materials.soil.shear_modulus_MPa"
name = "G"
values = [200, 300, 400]
[[metrics]]
name = "peak_ax"
kind = "peak_acceleration"
receiver = "top"
component = "x"
"""


def rows(db):
    cols = [r[1] for r in db.execute("PRAGMA table_info(samples)") if r[1] not in ("wall_s", "resumed", "host", "updated")]
    return db.execute("SELECT " + ", ".join(f'"{c}"' for c in cols) + " FROM samples ORDER BY hash").fetchall()


def test_campaign_from_python_is_the_programs(tmp_path):
    f = tmp_path / "c.toml"
    f.write_text(CAMPAIGN.format(src=SRC))
    samples = mpsquake.campaign_samples(str(f))
    assert [s["index"] for s in samples] == [0, 1, 2]
    assert samples[1]["overrides"][-1] == "materials.soil.shear_modulus_MPa=300"
    s = mpsquake.campaign(str(f), str(tmp_path / "py"), threads=2, limit=2)
    assert (s["run"], s["done"]) == (2, 2)
    s = mpsquake.campaign(str(f), str(tmp_path / "py"), threads=1)  # resumes: the third only
    assert (s["skipped"], s["run"]) == (2, 1)
    py_rows = rows(sqlite3.connect(tmp_path / "py" / "campaign.sqlite"))
    assert len(py_rows) == 3 and all(r[2] == "done" for r in py_rows)
    if PROGRAM:
        subprocess.run([PROGRAM, "campaign", str(f), "--out", str(tmp_path / "prog"), "--quiet"], check=True,
                       stdout=subprocess.DEVNULL)
        assert rows(sqlite3.connect(tmp_path / "prog" / "campaign.sqlite")) == py_rows


def test_bad_campaign_raises_scene_error(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(CAMPAIGN.format(src=SRC).replace("kind = \"peak_acceleration\"", "kind = \"peak\""))
    with pytest.raises(mpsquake.SceneError, match=r"bad.toml:9:8: metrics\[0\].kind: expected one of"):
        mpsquake.campaign(str(f), str(tmp_path / "o"))


def test_calibrate_from_python(tmp_path):
    ref = tmp_path / "ref"
    sim = mpsquake.Simulation(mpsquake.load_scene(os.path.join(SRC, "tests/data/block.toml"),
                                                  {"materials.soil.shear_modulus_MPa": 300}), threads=1)
    sim.attach_output(str(ref))
    sim.run()
    del sim
    f = tmp_path / "cal.toml"
    f.write_text(f"""[calibration]
scene = "{SRC}/tests/data/block.toml"
rel_tol = 1e-3
max_evaluations = 30
[[unknowns]]
key = "materials.soil.shear_modulus_MPa"
name = "G"
min = 100
max = 1000
log = true
[target]
minimise = true
metric = {{ name = "e", kind = "nrmse", receiver = "top", component = "x", reference = "{ref}/receivers.csv", column = "top_ax" }}
""")
    r = mpsquake.calibrate(str(f), str(tmp_path / "cal"), threads=2)
    assert r["met"], r["message"]
    assert abs(r["answer"]["G"] / 300 - 1) < 0.01, r["answer"]
    again = mpsquake.calibrate(str(f), str(tmp_path / "cal"), threads=2)
    assert again["run_now"] == 0 and again["answer"] == r["answer"]


def test_ctrl_c_stops_a_campaign_and_it_resumes(tmp_path):
    import signal
    import threading
    f = tmp_path / "c.toml"
    f.write_text(f"""[campaign]
scene = "{SRC}/cases/centrifuge-collapse.toml"
set = ["lattice.D=2"]
checkpoint_s = 0.2
[[parameters]]
key = "materials.soil.cohesion_kPa"
values = [60, 120, 240, 480]
[[metrics]]
name = "stage"
kind = "collapse_stage"
""")
    threading.Timer(1.0, lambda: os.kill(os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        mpsquake.campaign(str(f), str(tmp_path / "o"), threads=2)
    db = sqlite3.connect(tmp_path / "o" / "campaign.sqlite")
    assert db.execute("select count(*) from samples where status = 'done'").fetchone()[0] < 4
    s = mpsquake.campaign(str(f), str(tmp_path / "o"), threads=2)
    assert s["done"] + s["skipped"] == 4
    assert db.execute("select count(*) from samples where status = 'done'").fetchone()[0] == 4
