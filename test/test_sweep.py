"""`treadgait sweep` on real Ray at a coarse mesh (8 intervals, 2 edits x 2 speeds): a worker
killed mid-sweep loses nothing and its case is retried; a case whose worker dies twice fails and
its warm neighbour starts cold; a rerun solves nothing; a case equals its own `treadgait
predict`; a Ray head on 127.0.0.1 (--address) gives the same table; every Ray port listens on
loopback only; bad grids are refused before any solve, naming the value."""
import json
import os
import re
import secrets
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from treadgait_ros.cli.main import main
from treadgait_ros.sweeps.case_store import CASES, predict_args
from treadgait_ros.sweeps.chains import parents, subtree_sizes
from treadgait_ros.sweeps.results_table import read_table, table_row, write_table
from treadgait_ros.sweeps.sweep_config import plan_sweep

GRID = """
treadgait_sweep:
  ros__parameters:
    belt_speeds: [1.0, 1.2]
    muscle_groups:
      plantarflexors: [soleus_r, gastroc_r, soleus_l, gastroc_l]
    strength:
      plantarflexors: [1.0, 0.8]
    settings: {intervals: 8, model_edits: []}   # the bundled model unedited: the sweep machinery, not the model
"""
ENV = dict(os.environ, RAY_USAGE_STATS_ENABLED="0", MPLBACKEND="Agg", TREADGAIT_THREADS="1")
MEASURES = ("objective", "step_time_s", "step_length_m", "peak_vgrf_bw", "peak_hip_extension_deg", "iterations")
RAY_PROCESSES = re.compile(r'"(ray::[^"]*|raylet|gcs_server|python[0-9.]*|ray)",pid=(\d+)')


def treadgait(*args, env=None) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-m", "treadgait_ros.cli.main", *map(str, args)], env=env or ENV,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def write_grid(folder: Path, text: str = GRID, name: str = "grid.yaml") -> Path:
    path = folder / name
    path.write_text(text)
    return path


def ray_listeners() -> list[tuple[str, str]]:
    """(local address, process) of every listening TCP socket of a Ray process or a driver."""
    out = subprocess.run(["ss", "-ltnpH"], capture_output=True, text=True).stdout
    found = []
    for line in out.splitlines():
        match = RAY_PROCESSES.search(line)
        if match and ("ray" in match.group(1) or "gcs" in match.group(1) or _is_ray_or_sweep(match.group(2))):
            found.append((line.split()[3], match.group(1)))
    return found


def _is_ray_or_sweep(pid: str) -> bool:
    try:
        cmdline = Path(f"/proc/{pid}/cmdline").read_text(errors="replace")
    except OSError:
        return False
    return "ray" in cmdline or "sweep" in cmdline


def loopback(address: str) -> bool:
    host = address.rsplit(":", 1)[0].strip("[]")
    return host in ("127.0.0.1", "::ffff:127.0.0.1", "::1")


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def killed(tmp_path_factory):
    """A 2-worker local sweep whose first worker is SIGKILLed as soon as it notes its attempt."""
    folder = tmp_path_factory.mktemp("sweep")
    out = folder / "out"
    proc = treadgait("sweep", "--config", write_grid(folder), "--out", out, "--workers", 2, "--json")
    victim, listeners, deadline = None, [], time.monotonic() + 600
    while proc.poll() is None and time.monotonic() < deadline:
        notes = sorted((out / CASES).glob("*/attempt_1.json")) if (out / CASES).is_dir() else []
        if victim is None and notes:
            facts = json.loads(notes[0].read_text())
            os.kill(facts["pid"], signal.SIGKILL)
            victim = (notes[0].parent.name, facts["pid"])
        if victim is not None and not listeners:
            time.sleep(1.0)
            listeners = ray_listeners()
        time.sleep(0.05)
    stdout, stderr = proc.communicate(timeout=60)
    return out, proc.returncode, stdout, stderr, victim, listeners


def test_killed_worker_loses_nothing_and_its_case_is_retried(killed):
    out, code, stdout, stderr, victim, _ = killed
    assert code == 0, stderr[-3000:]
    assert victim is not None
    rows = read_table(out / "results.parquet")
    assert len(rows) == 4 and all(r["converged"] and r["case_status"] == "finished" for r in rows), rows
    killed_row = next(r for r in rows if r["case"] == victim[0])
    assert killed_row["attempts"] == 2 and "worker failure" in killed_row["reasons"], killed_row
    record = json.loads((out / CASES / victim[0] / "case.json").read_text())
    assert record["attempts"][0]["pid"] == victim[1] and record["attempts"][0]["outcome"].startswith("worker failure")
    assert record["attempts"][1]["outcome"] == "converged"
    assert sum(r["attempts"] for r in rows) == 5   # the others once each
    summary = json.loads(stdout.strip().splitlines()[-1])
    assert summary["solved"] == 4 and summary["retried"] == 1 and summary["failed"] == 0
    csv = (out / "results.csv").read_text().splitlines()
    assert len(csv) == 5 and csv[0].startswith('"case","edit"')
    assert (out / "summary.png").stat().st_size > 0
    for row in rows:   # the usual predict files in every case folder
        for name in ("stride.sto", "grf.sto", "half_cycle.json", "measures.json", "gait.png", "settings.yaml"):
            assert (out / CASES / row["case"] / name).stat().st_size > 0, (row["case"], name)


def test_chains_warm_start_each_edit_from_its_cold_case(killed):
    out = killed[0]
    rows = read_table(out / "results.parquet")
    for edit in {r["edit"] for r in rows}:
        cold, warm = sorted((r for r in rows if r["edit"] == edit), key=lambda r: r["speed_mps"])
        assert cold["guess"] == "" and warm["guess"] == cold["case"], (cold, warm)
        assert warm["chosen_start"] == "guess"


def test_every_ray_port_listens_on_loopback_only(killed):
    listeners = killed[5]
    assert any("gcs_server" in p for _, p in listeners), listeners   # the snapshot saw Ray running
    assert all(loopback(address) for address, _ in listeners), listeners


def test_a_warm_case_equals_its_own_predict(killed, tmp_path):
    out = killed[0]
    record = next(json.loads(p.read_text()) for p in sorted((out / CASES).glob("*/case.json"))
                  if json.loads(p.read_text())["guess"])
    proc = treadgait(*predict_args(out, record, tmp_path / "alone"))
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr[-2000:]
    alone = json.loads(stdout.strip().splitlines()[-1])
    for name in MEASURES:
        assert alone[name] == record["measures"][name], name


def test_a_rerun_solves_nothing(killed):
    out = killed[0]
    before = {p: p.stat().st_mtime_ns for p in (out / CASES).glob("*/*")}
    grid = out.parent / "grid.yaml"
    proc = treadgait("sweep", "--config", grid, "--out", out, "--workers", 2)
    stdout, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr[-2000:]
    assert "solved nothing: all 4 cases were already finished" in stdout
    assert {p: p.stat().st_mtime_ns for p in (out / CASES).glob("*/*")} == before


@pytest.fixture(scope="module")
def head(tmp_path_factory):
    """`ray start --head` on 127.0.0.1 at free ports, in its own process group; killed at the end."""
    temp = tmp_path_factory.mktemp("ray")
    port = free_port()
    token = temp / "auth_token"   # this head's own token (Ray's token authentication)
    token.write_text(secrets.token_hex(32))
    token.chmod(0o600)
    client = dict(RAY_AUTH_MODE="token", RAY_AUTH_TOKEN_PATH=str(token))
    env = dict(ENV, RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER="0", **client)
    proc = subprocess.Popen(
        [str(Path(sys.executable).parent / "ray"), "start", "--head", "--block", "--node-ip-address=127.0.0.1",
         f"--port={port}", "--include-dashboard=false", "--disable-usage-stats", "--num-cpus=2",
         f"--temp-dir={temp}"],
        env=env, stdout=subprocess.DEVNULL, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline and proc.poll() is None:
            with socket.socket() as s:
                if s.connect_ex(("127.0.0.1", port)) == 0:
                    break
            time.sleep(0.5)
        assert proc.poll() is None, f"ray start --head exited with {proc.returncode}"
        time.sleep(3)   # the raylet registers after the GCS answers
        yield f"127.0.0.1:{port}", client
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=2)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
    time.sleep(2)
    left = subprocess.run(["pgrep", "-f", str(temp)], capture_output=True, text=True).stdout.split()
    assert not left, f"Ray processes of the test head still run: {left}"


def test_the_same_sweep_through_address_gives_the_same_table(killed, head, tmp_path):
    address, client = head
    out = tmp_path / "out"
    proc = treadgait("sweep", "--config", write_grid(tmp_path), "--out", out, "--address", address, "--workers", 2,
                     env=dict(ENV, **client))
    listeners, deadline = [], time.monotonic() + 600
    while proc.poll() is None and time.monotonic() < deadline:
        if not listeners and (out / CASES).is_dir():
            listeners = ray_listeners()
        time.sleep(0.2)
    stdout, stderr = proc.communicate(timeout=60)
    assert proc.returncode == 0, stderr[-3000:]
    assert listeners and all(loopback(a) for a, _ in listeners), listeners
    local = {r["case"]: r for r in read_table(killed[0] / "results.parquet")}
    remote = {r["case"]: r for r in read_table(out / "results.parquet")}
    assert set(local) == set(remote)
    for case, row in remote.items():
        for name in MEASURES + ("edit", "speed_mps", "guess", "converged"):
            assert row[name] == local[case][name], (case, name)


def test_a_failed_case_is_recorded_retried_and_never_stops_the_others(tmp_path):
    capped = "settings: {intervals: 8, model_edits: [], max_iterations: 2, strategy: {limited_memory_iterations: 1}}"
    grid = GRID.replace("settings: {intervals: 8, model_edits: []}", capped)
    grid = grid.replace("plantarflexors: [1.0, 0.8]", "plantarflexors: [1.0]")
    out = tmp_path / "out"
    proc = treadgait("sweep", "--config", write_grid(tmp_path, grid), "--out", out, "--workers", 2, "--json")
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 1, stderr[-3000:]
    summary = json.loads(stdout.strip().splitlines()[-1])
    assert summary["failed"] == 2 and summary["retried"] == 2
    rows = read_table(out / "results.parquet")
    assert len(rows) == 2
    for row in rows:
        assert row["case_status"] == "failed" and row["attempts"] == 2
        assert "not converged: Maximum_Iterations_Exceeded" in row["reasons"], row
    assert all(r["guess"] == "" for r in rows)   # the failed root gives no guess: its neighbour starts cold


def test_a_case_whose_worker_dies_twice_fails_and_its_warm_neighbour_starts_cold(tmp_path):
    grid = GRID.replace("plantarflexors: [1.0, 0.8]", "plantarflexors: [1.0]")
    out = tmp_path / "out"
    proc = treadgait("sweep", "--config", write_grid(tmp_path, grid), "--out", out, "--workers", 2, "--json")
    victims, deadline = [], time.monotonic() + 300   # the cold case's two workers, as each notes its attempt
    while proc.poll() is None and time.monotonic() < deadline and len(victims) < 2:
        notes = sorted((out / CASES).glob(f"*/attempt_{len(victims) + 1}.json")) if (out / CASES).is_dir() else []
        if notes and (not victims or notes[-1].parent.name == victims[0][0]):
            pid = json.loads(notes[-1].read_text())["pid"]
            os.kill(pid, signal.SIGKILL)
            victims.append((notes[-1].parent.name, pid))
        time.sleep(0.05)
    stdout, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 1, stderr[-3000:]
    assert len(victims) == 2 and victims[0][0] == victims[1][0], victims
    summary = json.loads(stdout.strip().splitlines()[-1])
    assert summary["failed"] == 1 and summary["solved"] == 1 and summary["retried"] == 1
    dead = json.loads((out / CASES / victims[0][0] / "case.json").read_text())
    assert dead["status"] == "failed" and [a["pid"] for a in dead["attempts"]] == [v[1] for v in victims]
    assert all(a["outcome"].startswith("worker failure") for a in dead["attempts"]), dead["attempts"]
    assert dead["reason"] == dead["attempts"][-1]["outcome"] and "Error" in dead["reason"], dead["reason"]
    warm = next(r for r in read_table(out / "results.parquet") if r["case"] != victims[0][0])
    assert warm["case_status"] == "finished" and warm["attempts"] == 1 and warm["guess"] == "", warm


@pytest.mark.parametrize("change, named", [
    (("plantarflexors: [1.0, 0.8]", "soleus_x: [0.5]"), "soleus_x"),
    (("belt_speeds: [1.0, 1.2]", "belt_speeds: [1.0, 2.5]"), "2.5"),
    (("belt_speeds: [1.0, 1.2]", "belt_speeds: []"), "empty grid: sweep belt_speeds is empty"),
    (("plantarflexors: [1.0, 0.8]", "plantarflexors: []"), "empty grid: sweep strength.plantarflexors is empty"),
    (("{intervals: 8,", "{intervalls: 8,"), "intervalls"),
    (("belt_speeds: [1.0, 1.2]", "belt_speeds: [[1.0, 1.2]]"), "[1.0, 1.2]"),
    (("model_edits: []}", "model_edits: []}\n    edits: {shoe: {contact_stiffness_scale: {heel_r: 0.5}}}"),
     "heel_r"),
    (("model_edits: []}", "model_edits: []}\n    edits: {shoe: {contact_stifness_scale: {contactHeel_r: 0.5}}}"),
     "contact_stifness_scale"),
    (("model_edits: []}", "model_edits: []}\n    edits: {achilles: {compliant_tendons: [achilles_r]}}"),
     "achilles_r"),
    (("model_edits: []}", "model_edits: []}\n    edits: {achilles: {compliant_tendons: all}}"),
     "compliant_tendons must be a list"),
    (("model_edits: []}",   # on the bundled model unedited: rigid tendons
      "model_edits: []}\n    edits: {one_side: {compliant_tendons: [soleus_r]}}"),
     "both or neither of soleus_l and soleus_r"),
])
def test_bad_grids_are_refused_before_any_solve(tmp_path, capsys, change, named):
    out = tmp_path / "out"
    code = main(["sweep", "--config", str(write_grid(tmp_path, GRID.replace(*change))), "--out", str(out)])
    err = capsys.readouterr().err
    assert code == 2 and named in err and err.count("\n") == 1, err
    assert not out.exists()


def test_chains_are_trees_from_the_middle_speed():
    plan = plan_sweep({"belt_speeds": [0.6, 0.8, 1.0, 1.2, 1.4], "settings": {"intervals": 8},
                       "mass_scale": [1.0, 1.1]})
    parent = parents(plan)
    by_speed = {(c.edit.name, c.speed): c for c in plan.cases}
    for edit in ("mass=1", "mass=1.1"):
        assert parent[by_speed[(edit, 1.0)]] is None
        assert parent[by_speed[(edit, 0.8)]] is by_speed[(edit, 1.0)]
        assert parent[by_speed[(edit, 0.6)]] is by_speed[(edit, 0.8)]
        assert parent[by_speed[(edit, 1.4)]] is by_speed[(edit, 1.2)]
        assert subtree_sizes(parent)[by_speed[(edit, 1.0)]] == 5


def test_named_edits_carry_contact_edits_into_their_cases():
    plan = plan_sweep({"belt_speeds": [1.2], "settings": {"intervals": 8},
                       "edits": {"shoe": {"contact_stiffness_scale": {"contactHeel_r": 0.5, "contactHeel_l": 0.5}},
                                 "weak": {"muscle_force_scale": {"soleus_r": 0.5}}}})
    edits = {c.edit.name: c.edit.edits for c in plan.cases}
    assert edits["shoe"].contact_stiffness_scale == {"contactHeel_r": 0.5, "contactHeel_l": 0.5}
    assert edits["weak"].contact_stiffness_scale == {} and edits["weak"].muscle_force_scale == {"soleus_r": 0.5}
    # each after the settings' model_edits (config/gait.yaml: compliant tendons, then heel pads)
    default = plan.settings.read_edits()
    assert default.contact_dissipation_scale and len(edits["weak"].compliant_tendons) == 18
    assert edits["weak"].contact_dissipation_scale == edits["shoe"].contact_dissipation_scale == \
        default.contact_dissipation_scale
    assert edits["weak"].tendon_strain == default.tendon_strain


def test_named_edits_make_tendons_compliant_and_the_table_lists_them(tmp_path):
    """compliant_tendons takes muscles, groups or [all]; each case's edits name every compliant
    muscle, and the table's compliant_tendons column lists them ("none" for rigid tendons)."""
    achilles = ["gastroc_l", "gastroc_r", "soleus_l", "soleus_r"]
    plan = plan_sweep({"belt_speeds": [1.2], "settings": {"intervals": 8, "model_edits": []},   # rigid tendons
                       "muscle_groups": {"plantarflexors": ["soleus_r", "gastroc_r", "soleus_l", "gastroc_l"]},
                       "edits": {"rigid": {}, "achilles": {"compliant_tendons": ["plantarflexors"],
                                                           "tendon_strain": {"plantarflexors": 0.1}},
                                 "all": {"compliant_tendons": ["all"]}}})
    edits = {c.edit.name: c.edit.edits for c in plan.cases}
    assert edits["rigid"].compliant_tendons == ()
    assert list(edits["achilles"].compliant_tendons) == achilles
    assert edits["achilles"].tendon_strain == dict.fromkeys(achilles, 0.1) and edits["all"].tendon_strain == {}
    assert len(edits["all"].compliant_tendons) == 18 and "all" not in edits["all"].compliant_tendons
    records = [{"case": name, "edit": name, "edits": e.as_dict(), "surface": "treadmill", "speed_mps": 1.2,
                "status": "finished", "attempts": [], "measures": None} for name, e in edits.items()]
    write_table(tmp_path, records)
    column = {row["edit"]: row["compliant_tendons"] for row in read_table(tmp_path / "results.parquet")}
    assert column["rigid"] == "none" and column["achilles"] == ", ".join(achilles)
    strains = {row["edit"]: json.loads(row["tendon_strain"]) for row in read_table(tmp_path / "results.parquet")}
    assert strains["achilles"] == dict.fromkeys(achilles, 0.1) and strains["rigid"] == {}
    assert table_row(records[2])["compliant_tendons"].count(", ") == 17
