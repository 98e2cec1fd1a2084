"""Let the units import the cores from src/ without a sourced workspace (no ROS needed)."""
import os
import sys

SRC = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'src')
try:
    import person_follower  # noqa: F401  (from a sourced .ws/devel, which also has the messages)
except ImportError:
    sys.path.insert(0, SRC)
