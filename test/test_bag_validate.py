"""`treadgait bag-validate`: recomputed measures agree with a bag's GaitSolutions; tampering is caught."""
from __future__ import annotations

import json
import shutil
import struct

import numpy as np
import pytest

from conftest import COARSE_SPEED, UNEDITED_CONFIG
from mcap.reader import make_reader
from rosbags.rosbag2 import Reader as RosbagsReader

from ros_env import MSGS_PREFIX, VENV_BIN, requires_msgs
from treadgait_ros.cli.main import main as treadgait
from treadgait_ros.planning import model_id, plan_from_result, solution_fields
from treadgait_ros.recording.reader import BagReader
from treadgait_ros.recording.repair import is_complete
from treadgait_ros.recording.typedefs import MessageDefinitions
from treadgait_ros.recording.writer import BagWriter

pytestmark = requires_msgs   # the GaitSolution definition comes from the built treadgait_msgs

TYPE = "treadgait_msgs/msg/GaitSolution"
T0 = 1_700_000_000_000_000_000  # ns


@pytest.fixture(scope="module")
def solved(coarse_gait):
    """(model, GaitSolution fields) of one small solve."""
    settings, model, result = coarse_gait
    name = model_id(settings.model_file, model.edits, settings.conditional_switch_width)
    return model, solution_fields(model, plan_from_result(result), name)


def write_bag(path, fields_list, extra_topic=False, crashed=None):
    """A bag of GaitSolution messages with these fields (and a Float64 topic if asked). With
    `crashed` (a folder), its file is also copied there as a SIGKILL after the last flush
    would leave it: no summary, no footer, no metadata.yaml."""
    definitions = MessageDefinitions([MSGS_PREFIX, VENV_BIN.parent])
    definitions.get(TYPE)
    store = definitions.typestore
    types = store.types
    with BagWriter(path, definitions=definitions) as writer:
        writer.add_topic("/gait/solution", TYPE)
        if extra_topic:
            writer.add_topic("/treadmill/belt_speed_cmd", "std_msgs/msg/Float64")
            writer.write("/treadmill/belt_speed_cmd", b"\x00\x01\x00\x00" + struct.pack("<d", COARSE_SPEED), T0)
        for i, fields in enumerate(fields_list):
            values = dict(fields)
            for name in ("time", "positions", "velocities", "activations", "measure_values"):
                values[name] = np.asarray(values[name], dtype=np.float64)
            for foot in ("grf_left", "grf_right"):
                values[foot] = [types["geometry_msgs/msg/Vector3"](x=x, y=y, z=z) for x, y, z in values[foot].tolist()]
            header = types["std_msgs/msg/Header"](stamp=types["builtin_interfaces/msg/Time"](sec=i, nanosec=0),
                                                  frame_id="treadmill")
            msg = types[TYPE](header=header, **values)
            writer.write("/gait/solution", bytes(store.serialize_cdr(msg, TYPE)), T0 + (i + 1) * 10**9)
        if crashed is not None:
            writer.flush()
            crashed.mkdir()
            shutil.copy(writer.files[0], crashed / writer.files[0].name)
    return path


def test_recorded_solutions_agree(tmp_path, solved, capsys):
    _, fields = solved
    bag = write_bag(tmp_path / "bag", [fields, {**fields, "from_cache": True}], extra_topic=True)
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--plots", str(tmp_path / "plots")]) == 0
    out = capsys.readouterr().out
    assert "2 gait solutions" in out and out.count(f"{COARSE_SPEED:.3f} m/s") == 2 and "DISAGREES" not in out
    assert (tmp_path / "plots" / "gait.png").stat().st_size > 10_000
    assert (tmp_path / "plots" / "timeline.png").stat().st_size > 10_000


def test_a_changed_measure_or_grf_is_reported(tmp_path, solved, capsys):
    _, fields = solved
    values = list(fields["measure_values"])
    values[fields["measure_names"].index("step_length_m")] += 1e-3       # 1 mm
    grf = fields["grf_right"].copy()
    grf[3, 2] += 1.0                                                      # 1 N on one sample
    bag = write_bag(tmp_path / "bag", [fields, {**fields, "measure_values": values}, {**fields, "grf_right": grf}])
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    assert [r["agrees"] for r in report["results"]] == [True, False, False]
    assert report["results"][1]["worst"] == "step_length_m"
    bad = {row["name"]: row for row in report["results"][2]["rows"] if not row["agrees"]}
    assert list(bad) == ["grf_max_gap_n"] and bad["grf_max_gap_n"]["recomputed"] == pytest.approx(1.0)
    # a tolerance wide enough for the tampering accepts the bag
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--atol", "2.0"]) == 0


def test_strategy_fields_are_checked(tmp_path, solved, capsys):
    """The chosen objective must be the published measure's, and a converged solution must have
    had a converged start."""
    _, fields = solved
    assert fields["starts_tried"] >= 1 and 1 <= fields["starts_converged"] <= fields["starts_tried"]
    bag = write_bag(tmp_path / "bag", [{**fields, "objective": fields["objective"] * 1.01},
                                       {**fields, "starts_converged": 0}])
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG), "--json"]) == 1
    report = json.loads(capsys.readouterr().out)
    bad = [[row["name"] for row in r["rows"] if not row["agrees"]] for r in report["results"]]
    assert bad == [["objective"], ["starts_converged", "starts_converged_of_tried"]]


@pytest.mark.parametrize("case", ["other model", "no solutions", "no bag", "missing measure"])
def test_bad_input_exits_2_or_1(tmp_path, solved, case, capsys):
    _, fields = solved
    if case == "other model":
        bag, code, text = write_bag(tmp_path / "bag", [{**fields, "model_id": "2D_gait@000000000000"}]), 2, \
            "solution of model '2D_gait@000000000000', but the model given is"
    elif case == "no solutions":
        bag, code, text = write_bag(tmp_path / "bag", [], extra_topic=True), 2, "no /gait/solution message"
    elif case == "no bag":
        bag, code, text = tmp_path / "missing", 2, "no such folder or file"
    else:
        names = [n for n in fields["measure_names"] if n != "peak_vgrf_bw"]
        values = [v for n, v in zip(fields["measure_names"], fields["measure_values"]) if n != "peak_vgrf_bw"]
        bag, code, text = write_bag(tmp_path / "bag", [{**fields, "measure_names": names, "measure_values": values}]), \
            1, "peak_vgrf_bw: recomputed"
    assert treadgait(["bag-validate", str(bag), "--config", str(UNEDITED_CONFIG)]) == code
    captured = capsys.readouterr()
    assert text in captured.out + captured.err


def test_a_bag_cut_short_is_repaired_and_then_validates(tmp_path, solved, capsys):
    """A recorder killed after its last flush: bag-repair rebuilds summary, footer and
    metadata.yaml, keeping every flushed message; then the mcap and rosbags readers open it
    by its index and bag-validate agrees."""
    _, fields = solved
    crashed = tmp_path / "crashed"
    write_bag(tmp_path / "bag", [fields, {**fields, "from_cache": True}, fields], extra_topic=True,
              crashed=crashed)
    [cut] = list(crashed.glob("*.mcap"))
    assert not is_complete(cut) and not (crashed / "metadata.yaml").exists()
    before = [(m.topic, m.data, m.log_time_ns) for m in BagReader(crashed).read_all()]
    assert len(before) == 4
    assert treadgait(["bag-repair", str(crashed), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["files"] == [{"name": cut.name, "rewritten": True, "messages": 4}]
    assert is_complete(cut) and (crashed / f"{cut.name}.broken").is_file()
    with cut.open("rb") as stream:
        summary = make_reader(stream).get_summary()
    assert summary.statistics.message_count == 4 and summary.chunk_indexes
    with RosbagsReader(crashed) as reader:
        assert reader.message_count == 4
        assert {c.topic: c.msgcount for c in reader.connections} == {
            "/gait/solution": 3, "/treadmill/belt_speed_cmd": 1}
    assert [(m.topic, m.data, m.log_time_ns) for m in BagReader(crashed).read_all()] == before
    assert treadgait(["bag-validate", str(crashed), "--config", str(UNEDITED_CONFIG)]) == 0
    # a second repair finds the bag complete and leaves its file alone
    assert treadgait(["bag-repair", str(crashed)]) == 0
    assert "complete, 4 messages" in capsys.readouterr().out


def test_a_file_that_is_not_mcap_is_named(tmp_path, capsys):
    folder = tmp_path / "bag"
    folder.mkdir()
    (folder / "bag_0.mcap").write_bytes(b"not a recording at all")
    assert treadgait(["bag-validate", str(folder), "--config", str(UNEDITED_CONFIG)]) == 2
    assert "bag_0.mcap': not an MCAP file" in capsys.readouterr().err
    assert treadgait(["bag-repair", str(folder)]) == 2
    assert "not an MCAP file" in capsys.readouterr().err


@pytest.mark.parametrize("start", [b"", b"\x89MCA"], ids=["empty", "cut-magic"])
def test_a_file_killed_as_it_began_repairs_to_an_empty_bag(tmp_path, start):
    folder = tmp_path / "bag"
    folder.mkdir()
    (folder / "bag_0.mcap").write_bytes(start)
    reader = BagReader(folder)
    assert reader.read_all() == [] and reader.truncated == [folder / "bag_0.mcap"]
    assert treadgait(["bag-repair", str(folder)]) == 0
    assert is_complete(folder / "bag_0.mcap")
    with RosbagsReader(folder) as bag:
        assert bag.message_count == 0
