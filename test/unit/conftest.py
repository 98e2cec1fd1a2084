"""Let the units import the cores from src/ without a sourced workspace (no ROS needed):
person_follower from src/, follower_nav (its own catkin package) from src/follower_nav/src/."""
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SOURCES = (os.path.join(ROOT, 'src'), os.path.join(ROOT, 'src', 'follower_nav', 'src'))
try:
    import person_follower  # noqa: F401  (from a sourced .ws/devel, which also has the messages)
    import follower_nav  # noqa: F401
except ImportError:
    for source in reversed(SOURCES):
        sys.path.insert(0, source)
