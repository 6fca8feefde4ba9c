"""Where the shipped models and scenarios live."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
MODELS = ROOT / "models"
SCENARIOS = ROOT / "scenarios"
RENDERS = ROOT / "renders"

ROSBOT_XML = MODELS / "rosbot" / "rosbot.xml"
ROSBOT_SCENE = MODELS / "rosbot" / "scene.xml"
CRAZYFLIE_XML = MODELS / "crazyflie" / "crazyflie.xml"
CRAZYFLIE_SCENE = MODELS / "crazyflie" / "scene.xml"
