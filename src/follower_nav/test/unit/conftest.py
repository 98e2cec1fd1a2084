"""Let follower_nav's units import it from src/ without a sourced workspace (no ROS needed)."""
import os
import sys

SRC = os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), 'src')
try:
    import follower_nav  # noqa: F401  (from a sourced workspace's devel space)
except ImportError:
    sys.path.insert(0, SRC)
