"""Overhead-camera perception: cube tops and plates from RGB + depth, merged into the scene map."""

from langrobot.perception.merge import MATCH_RADIUS, merge
from langrobot.perception.observe import (
    DEFAULT_PARAMS,
    Observation,
    SeenCube,
    SeenPlate,
    VisionParams,
    observe,
)
from langrobot.perception.scan import ScanResult, scan
from langrobot.perception.scene_map import load_scene_map, save_scene_map, scene_map_dict

__all__ = [
    "DEFAULT_PARAMS",
    "MATCH_RADIUS",
    "Observation",
    "ScanResult",
    "SeenCube",
    "SeenPlate",
    "VisionParams",
    "load_scene_map",
    "merge",
    "observe",
    "save_scene_map",
    "scan",
    "scene_map_dict",
]
