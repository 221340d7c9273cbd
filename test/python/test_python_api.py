"""The haf_grasp Python module (doc/python.md) against the command-line tools.

Run by `make test` (cmake/haf_python.cmake sets PYTHONPATH to the devel python dir and
HAF_SHARED_DIR, HAF_DETECT_BIN, HAF_PLAN_BIN). Missing shared data is a failure, not a skip.
"""
import json
import os
import struct
import subprocess
import sys
import threading

import numpy as np
import pytest

import haf_grasp

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "scripts"))
from lzf import lzf_decompress  # noqa: E402

SHARED = os.environ.get("HAF_SHARED_DIR", "")
DETECT_BIN = os.environ.get("HAF_DETECT_BIN", "")
PLAN_BIN = os.environ.get("HAF_PLAN_BIN", "")
VECTOR_FIELDS = ("center", "finger_points", "approach", "closing")
SCALAR_FIELDS = ("score", "roll", "tilt", "width_fraction", "opening_width")


def shared_cloud(name):
    path = os.path.join(SHARED, "data", "real_clouds", name)
    assert os.path.isfile(path), "shared cloud missing: %s (HAF_SHARED_DIR=%r)" % (path, SHARED)
    return path


# --- a small PCD reader (x, y, z float fields; ascii, binary, binary_compressed) ---------------

def read_pcd(path):
    with open(path, "rb") as f:
        raw = f.read()
    header, pos = {}, 0
    while True:
        end = raw.index(b"\n", pos)
        line = raw[pos:end].decode("ascii").strip()
        pos = end + 1
        if not line or line.startswith("#"):
            continue
        key, *values = line.split()
        header[key] = values
        if key == "DATA":
            break
    fields, sizes, types = header["FIELDS"], list(map(int, header["SIZE"])), header["TYPE"]
    assert all(int(c) == 1 for c in header.get("COUNT", ["1"] * len(fields)))
    n = int(header["POINTS"][0])
    dtypes = [np.dtype("<%s%d" % ({"F": "f", "I": "i", "U": "u"}[t], s)) for t, s in zip(types, sizes)]
    kind = header["DATA"][0]
    if kind == "ascii":
        table = np.loadtxt(raw[pos:].decode("ascii").splitlines(), dtype=np.float64, ndmin=2)
        columns = {f: table[:, k] for k, f in enumerate(fields)}
    elif kind == "binary":
        rec = np.frombuffer(raw[pos:], dtype=np.dtype(list(zip(fields, dtypes))), count=n)
        columns = {f: rec[f] for f in fields}
    else:  # binary_compressed: sizes, then LZF of the field-major data
        packed, unpacked = struct.unpack("<II", raw[pos:pos + 8])
        data = lzf_decompress(raw[pos + 8:pos + 8 + packed], unpacked)
        columns, offset = {}, 0
        for f, dt in zip(fields, dtypes):
            columns[f] = np.frombuffer(data, dtype=dt, count=n, offset=offset)
            offset += n * dt.itemsize
    return np.stack([columns["x"], columns["y"], columns["z"]], axis=1).astype(np.float32)


# --- helpers ------------------------------------------------------------------------------------

_detectors = {}


def detector(profile):
    if profile not in _detectors:
        _detectors[profile] = haf_grasp.Detector(profile=profile)
    return _detectors[profile]


def haf_detect(path, *args):
    assert os.path.isfile(DETECT_BIN), "haf_detect not built: %r" % DETECT_BIN
    run = subprocess.run([DETECT_BIN, path, *args], capture_output=True, text=True, timeout=600)
    assert run.returncode in (0, 8), run.stderr
    return json.loads(run.stdout)


def assert_same_grasps(expected, result):
    """expected: haf_detect's JSON; result: a haf_grasp.DetectionResult."""
    assert result.status == expected["status"]
    assert len(result) == len(expected["grasps"])
    for want, got in zip(expected["grasps"], result):
        for key in SCALAR_FIELDS:
            assert getattr(got, key) == pytest.approx(want[key], abs=1e-9), key
        for key in VECTOR_FIELDS:
            np.testing.assert_allclose(getattr(got, key), np.array(want[key]), atol=1e-9, err_msg=key)
    mine = result.to_dict()
    assert mine["grasps"] == expected["grasps"]
    assert mine["hypotheses"] == expected["hypotheses"]
    assert mine["windows_classified"] == expected["windows_classified"]
    assert mine["search_area"] == expected["search_area"]


# --- detection ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", ["table1_kinect.pcd", "pcd1.pcd"])
def test_load_cloud_reads_what_numpy_reads(name):
    path = shared_cloud(name)
    mine = haf_grasp.load_cloud(path)
    assert mine.dtype == np.float32 and mine.ndim == 2 and mine.shape[1] == 3
    np.testing.assert_array_equal(mine, read_pcd(path))


@pytest.mark.parametrize("name,profile", [("table1_kinect.pcd", "top"), ("table2_kinect.pcd", "top"),
                                          ("pcd1.pcd", "top"), ("table1_kinect.pcd", "full")])
def test_same_grasps_as_haf_detect(name, profile):
    path = shared_cloud(name)
    expected = haf_detect(path, "--top", "5", "--profile", profile)
    assert expected["grasps"], "haf_detect found no grasp on %s" % name
    result = detector(profile).detect(read_pcd(path), top_k=5)
    assert_same_grasps(expected, result)
    assert result.hypotheses_done == result.hypotheses_total > 0
    assert result[0].score == max(g.score for g in result)


def test_float64_points_and_per_call_parameters_match_the_cli_options():
    path = shared_cloud("table1_kinect.pcd")
    expected = haf_detect(path, "--top", "3", "--search-center", "0.15", "0.2", "0.1",
                          "--search-size", "0.2", "0.25", "--min-height", "0.03", "--threads", "1")
    points = read_pcd(path).astype(np.float64)
    result = detector("top").detect(points, top_k=3, search_center=(0.15, 0.2, 0.1),
                                    search_size=[0.2, 0.25], min_center_height=0.03, threads=1)
    assert_same_grasps(expected, result)
    # the Detector's own parameters are unchanged by a per-call override
    assert detector("top").parameters["top_k"] == 10
    assert detector("top").parameters["search_center"] is None


def test_grasp_centring_parameters_match_the_cli_options():
    path = shared_cloud("table1_kinect.pcd")
    assert detector("top").parameters["center_max_shift"] == pytest.approx(0.02)
    assert detector("top").parameters["center_drop"] == pytest.approx(0.005)
    off = haf_detect(path, "--top", "5", "--center-shift", "0")
    assert_same_grasps(off, detector("top").detect(read_pcd(path), top_k=5, center_max_shift=0.0))
    deep = haf_detect(path, "--top", "5", "--center-drop", "0.02")
    assert_same_grasps(deep, detector("top").detect(read_pcd(path), top_k=5, center_drop=0.02))
    # centring moves some of the five grasps on this cloud, and none by more than 2 cm (finger
    # reach off on both sides, else the two lists need not hold the same grasps)
    on = haf_detect(path, "--top", "5", "--min-reach", "0")
    off = haf_detect(path, "--top", "5", "--center-shift", "0", "--min-reach", "0")
    moved = [np.linalg.norm(np.subtract(a["center"], b["center"]))
             for a, b in zip(on["grasps"], off["grasps"])]
    assert max(moved) > 0.001 and max(moved) <= 0.02 + 1e-6


def test_finger_reach_parameter_matches_the_cli_option():
    path = shared_cloud("table1_kinect.pcd")
    assert detector("top").parameters["min_finger_reach"] == pytest.approx(0.03)
    off = haf_detect(path, "--top", "10", "--min-reach", "0")
    result = detector("top").detect(read_pcd(path), top_k=10, min_finger_reach=0.0)
    assert_same_grasps(off, result)
    assert result.grasps_unreachable == 0 and off["grasps_unreachable"] == 0
    # a 10 cm reach leaves out grasps that the default keeps; the two sides count them alike
    deep = haf_detect(path, "--top", "10", "--min-reach", "0.1")
    result = detector("top").detect(read_pcd(path), top_k=10, min_finger_reach=0.1)
    assert_same_grasps(deep, result)
    assert result.grasps_unreachable == deep["grasps_unreachable"] > 0


def test_balance_parameter_matches_the_cli_option():
    # pcd1: the default limit leaves out grasps near the ends of its objects, in Python as in
    # haf_detect; with the check off none is left out
    path = shared_cloud("pcd1.pcd")
    assert detector("top").parameters["max_moment"] == pytest.approx(2.5e-5)
    assert detector("top").parameters["max_tilt_fraction"] == pytest.approx(0.5)
    cli = haf_detect(path, "--top", "10")
    result = detector("top").detect(read_pcd(path), top_k=10)
    assert_same_grasps(cli, result)
    assert result.grasps_unbalanced == cli["grasps_unbalanced"] > 0
    off = haf_detect(path, "--top", "10", "--max-moment", "0", "--max-tilt-fraction", "0")
    result = detector("top").detect(read_pcd(path), top_k=10, max_moment=0.0, max_tilt_fraction=0.0)
    assert_same_grasps(off, result)
    assert result.grasps_unbalanced == 0 and off["grasps_unbalanced"] == 0
    with pytest.raises(ValueError, match="max_moment"):
        detector("top").detect(read_pcd(path), max_moment=-1.0)
    with pytest.raises(ValueError, match="max_tilt_fraction"):
        detector("top").detect(read_pcd(path), max_tilt_fraction=-1.0)


def test_search_score_offset_matches_the_cli_option():
    # The full search ranks tilted and narrowed grasps 20 lower by default; 0 is the raw ranking,
    # in Python as in haf_detect --search-score-offset
    path = shared_cloud("pcd1.pcd")
    assert detector("full").parameters["search_score_offset"] == pytest.approx(-20.0)
    for offset in ("0", "-20"):
        cli = haf_detect(path, "--profile", "full", "--top", "5", "--search-score-offset", offset)
        result = detector("full").detect(read_pcd(path), top_k=5, search_score_offset=float(offset))
        assert_same_grasps(cli, result)
    with pytest.raises(ValueError, match="search_score_offset"):
        detector("full").detect(read_pcd(path), search_score_offset=float("nan"))


def test_sensor_origin_matches_the_cli_option():
    # A sensor 80 cm in front of the table and 60 cm up: zones it does not see into are left out,
    # in Python as in haf_detect --sensor-origin; without it an empty zone is free.
    path = shared_cloud("table2_kinect.pcd")
    origin = ("0", "-0.8", "0.6")
    cli = haf_detect(path, "--top", "10", "--sensor-origin", *origin)
    result = detector("top").detect(read_pcd(path), top_k=10, sensor_origin=[0.0, -0.8, 0.6])
    assert_same_grasps(cli, result)
    free = detector("top").detect(read_pcd(path), top_k=10)
    assert result.grasps_unreachable > free.grasps_unreachable
    none = detector("top").detect(read_pcd(path), top_k=10, sensor_origin=None).to_dict()
    assert none["grasps"] == free.to_dict()["grasps"]
    with pytest.raises(ValueError, match="sensor_origin"):
        detector("top").detect(read_pcd(path), sensor_origin=[0.0, 1.0])


def test_grasp_round_trips_through_the_json_dict():
    expected = haf_detect(shared_cloud("pcd1.pcd"), "--top", "1")["grasps"][0]
    g = haf_grasp.Grasp.from_dict(expected)
    assert g.to_dict() == expected
    assert g.finger_points.shape == (2, 3)


def test_png_is_written(tmp_path):
    out = tmp_path / "p.png"
    detector("top").detect(read_pcd(shared_cloud("pcd1.pcd")), top_k=3, png=out)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


BAD_ARRAYS = {
    "1-D": np.zeros(6, np.float32),
    "(N, 2)": np.zeros((5, 2), np.float32),
    "(N, 4)": np.zeros((5, 4)),
    "3-D": np.zeros((5, 3, 1)),
    "int": np.ones((5, 3), np.int64),
    "bool": np.ones((5, 3), bool),
    "object": np.array([[0.1, 0.2, None]] * 5, dtype=object),
    "str": np.array([["a", "b", "c"]] * 5),
    "ragged list": [[0.0, 0.0, 0.1], [0.0, 0.1]],
    "NaN only": np.full((5, 3), np.nan, np.float32),
    "empty": np.zeros((0, 3), np.float32),
}


@pytest.mark.parametrize("case", sorted(BAD_ARRAYS))
def test_bad_array_raises_value_error_with_a_message(case):
    with pytest.raises(ValueError) as e:
        detector("top").detect(BAD_ARRAYS[case])
    assert len(str(e.value)) > 10, "no message for %s" % case


def test_bad_array_messages_name_the_problem():
    with pytest.raises(ValueError, match=r"points: expected an \(N, 3\) array.*\(5, 2\)"):
        detector("top").detect(np.zeros((5, 2)))
    with pytest.raises(ValueError, match="points: dtype must be float32 or float64, got int64"):
        detector("top").detect(np.ones((5, 3), np.int64))
    with pytest.raises(haf_grasp.DetectionError, match="all 5 points are NaN or infinite") as e:
        detector("top").detect(np.full((5, 3), np.nan))
    assert e.value.code == "no_finite_points"


def test_core_errors_become_python_exceptions_with_the_core_message(tmp_path):
    points = read_pcd(shared_cloud("pcd1.pcd"))
    with pytest.raises(haf_grasp.DetectionError) as e:
        detector("top").detect(points, search_center=(50.0, 50.0, 0.0), search_size=(0.1, 0.1))
    assert e.value.code == "no_points_in_search_area" and str(e.value)
    with pytest.raises(haf_grasp.ModelError, match=str(tmp_path)):
        haf_grasp.Detector(model_dir=str(tmp_path))
    with pytest.raises(haf_grasp.CloudReadError) as e:
        haf_grasp.load_cloud(tmp_path / "missing.pcd")
    assert e.value.code == "cannot_open" and "missing.pcd" in str(e.value)
    (tmp_path / "bad.pcd").write_text("not a pcd\n")
    with pytest.raises(haf_grasp.CloudReadError) as e:
        haf_grasp.load_cloud(tmp_path / "bad.pcd")
    assert e.value.code == "corrupt"


def test_bad_parameters():
    with pytest.raises(ValueError, match="profile"):
        haf_grasp.Detector(profile="side")
    with pytest.raises(TypeError, match="unexpected parameter 'topk'.*top_k"):
        haf_grasp.Detector(topk=3)
    with pytest.raises(ValueError, match="top_k"):
        detector("top").detect(np.zeros((5, 3)), top_k=0)
    with pytest.raises(TypeError, match="top_k: expected an integer"):
        detector("top").detect(np.zeros((5, 3)), top_k=2.5)
    with pytest.raises(ValueError, match="table_from_input: not a rigid transform"):
        detector("top").detect(np.zeros((5, 3)), table_from_input=np.ones((4, 4)))


def run_in_thread_and_see_whether_the_gil_was_released(call):
    """With a huge switch interval a thread keeps the GIL until it gives it up. The main thread
    therefore runs again before `call` has finished only if `call` releases the GIL."""
    finished = threading.Event()
    errors = []

    def work():
        try:
            call()
        except BaseException as e:  # noqa: B902 - reported below
            errors.append(e)
        finished.set()

    old = sys.getswitchinterval()
    sys.setswitchinterval(1000.0)
    try:
        t = threading.Thread(target=work)
        t.start()
        released = not finished.is_set()
    finally:
        sys.setswitchinterval(old)
    t.join()
    assert not errors, errors
    return released


def test_detect_releases_the_gil():
    points = read_pcd(shared_cloud("table1_kinect.pcd"))
    det = detector("full")
    assert run_in_thread_and_see_whether_the_gil_was_released(lambda: det.detect(points))


def test_threads_get_the_same_result():
    points = read_pcd(shared_cloud("pcd1.pcd"))
    results = [None] * 3

    def work(k):
        results[k] = detector("top").detect(points, top_k=3).to_dict()["grasps"]

    threads = [threading.Thread(target=work, args=(k,)) for k in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert results[0] and results[0] == results[1] == results[2]


# --- planning -----------------------------------------------------------------------------------

def box_scene():
    """A table (z = 0) from -0.3 to 0.3 m with a 5 x 8 x 10 cm box on it at the origin."""
    g = np.arange(-0.3, 0.3, 0.005)
    x, y = np.meshgrid(g, g)
    table = np.stack([x.ravel(), y.ravel(), np.zeros(x.size)], axis=1)
    on_box = (np.abs(table[:, 0]) <= 0.025) & (np.abs(table[:, 1]) <= 0.04)
    top = table[on_box] + [0.0, 0.0, 0.10]
    sides = [np.stack([np.full(21, sx), np.full(21, sy), np.linspace(0, 0.1, 21)], axis=1)
             for sx in np.arange(-0.025, 0.026, 0.005) for sy in (-0.04, 0.04)]
    return np.concatenate([table[~on_box], top] + sides).astype(np.float32)


def test_plan_on_a_simple_scene_returns_a_status():
    points = box_scene()
    result = detector("top").detect(points, top_k=5)
    assert result.status == "ok" and len(result) > 0
    planner = haf_grasp.Planner(robot="schunk_lwa")
    plan = planner.plan(points, result)
    assert plan.status in ("ok", "no_ik", "no_path", "approach_collision", "timeout")
    assert plan.message or plan.ok
    if plan.ok:
        assert plan.approach.joint_names == planner.arm_joint_names
        assert plan.approach.positions.shape == (len(plan.approach), len(planner.arm_joint_names))
        assert 0 <= plan.grasp_index < len(result)
    # no grasps: the planner's own status, no exception
    assert planner.plan(points, []).status == "invalid_input"


def test_plan_matches_haf_plan():
    assert os.path.isfile(PLAN_BIN), "haf_plan not built: %r" % PLAN_BIN
    path = shared_cloud("table1_kinect.pcd")
    run = subprocess.run([PLAN_BIN, path, "--robot", "schunk_lwa"], capture_output=True, text=True,
                         timeout=600)
    expected = json.loads(run.stdout)
    points = read_pcd(path)
    plan = haf_grasp.Planner(robot="schunk_lwa").plan(points, detector("top").detect(points, top_k=10))
    assert plan.status == expected["status"]
    if plan.ok:
        assert plan.grasp_index == expected["grasp_index"]
        np.testing.assert_allclose(plan.adjusted_grasp.center, expected["adjusted_grasp"]["center"],
                                   atol=1e-9)
        assert len(plan.lift) == len(expected["trajectories"]["lift"]["points"])


def test_plan_bad_input():
    planner = haf_grasp.Planner(robot="schunk_lwa")
    grasps = detector("top").detect(box_scene(), top_k=1)
    with pytest.raises(ValueError, match="points: no finite point"):
        planner.plan(np.full((4, 3), np.nan), grasps)
    with pytest.raises(ValueError, match="points: dtype"):
        planner.plan(np.zeros((4, 3), np.int32), grasps)
    with pytest.raises(TypeError, match="grasps"):
        planner.plan(box_scene(), "not grasps")
    with pytest.raises(haf_grasp.RobotModelError) as e:
        haf_grasp.Planner(robot="no_such_robot")
    assert e.value.code == "unknown_robot"
    with pytest.raises(ValueError, match="planning_time"):
        haf_grasp.Planner(planning_time=-1.0)


def test_plan_releases_the_gil():
    points = box_scene()
    grasps = detector("top").detect(points, top_k=5)
    planner = haf_grasp.Planner(robot="schunk_lwa")
    assert run_in_thread_and_see_whether_the_gil_was_released(lambda: planner.plan(points, grasps))


def test_ros_messages_still_import_beside_the_module():
    from haf_grasp.msg import Grasp as GraspMsg  # genpy's, in the same package folder
    assert GraspMsg._type == "haf_grasp/Grasp"
    assert "Detector" in dir(haf_grasp) and haf_grasp.__version__
