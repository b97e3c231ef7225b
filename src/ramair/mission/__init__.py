"""Mission planning (§1): mission files, the geometry of a drop, release points, export."""

from ramair.mission.mission import Mission, load_mission
from ramair.mission.release import Plan, plan

__all__ = ["Mission", "Plan", "load_mission", "plan"]
