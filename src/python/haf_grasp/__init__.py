"""haf_grasp: grasps for unknown objects from point clouds (Height Accumulated Features).

    import haf_grasp
    points = haf_grasp.load_cloud("scene.pcd")          # (N, 3) float32, z up, table at z = 0
    result = haf_grasp.Detector(profile="top").detect(points, top_k=5)
    print(result.status, result[0].score, result[0].center)

Detector, DetectionResult, Grasp, Planner, PlanResult, Trajectory, load_cloud, robots and the
exceptions live in the compiled extension haf_grasp._core (doc/python.md). This package also
holds the ROS messages (haf_grasp.msg, haf_grasp.srv): the extension is loaded on first use of
one of its names, so `from haf_grasp.msg import Grasp` does not load it.
"""

import importlib as _importlib

_CORE_NAMES = (
    "Detector", "DetectionResult", "Grasp", "Planner", "PlanResult", "Trajectory",
    "load_cloud", "robots", "DetectionError", "CloudReadError", "ModelError",
    "RobotModelError", "DEFAULT_MODEL_DIR", "DEFAULT_ROBOTS_DIR", "__version__",
)

__all__ = [n for n in _CORE_NAMES if not n.startswith("__")]


def __getattr__(name):
    if name in _CORE_NAMES:
        core = _importlib.import_module("haf_grasp._core")
        value = getattr(core, name)
        globals()[name] = value
        return value
    raise AttributeError("module 'haf_grasp' has no attribute %r" % name)


def __dir__():
    return sorted(set(globals()) | set(_CORE_NAMES))
