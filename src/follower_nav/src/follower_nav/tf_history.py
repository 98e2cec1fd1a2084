"""What a tf buffer's history says about a lookup that failed: was the frame simply taken before
this node's data began?

A node that starts after its camera sees frames stamped before its own tf listener connected;
odometry's transforms from that time never reach its buffer, so such a frame can never be placed
in the map, and a warning about it says nothing a user can act on. A frame that is too old for a
buffer that has been filling for its whole cache length, or a transform that is missing
altogether, is another matter and keeps its warning. Plain Python over tf2's own description of
its buffer (``BufferCore.all_frames_as_yaml()``), no rospy.
"""
from typing import Dict, Iterator

import yaml


def parse_frames(frames_yaml: str) -> Dict[str, dict]:
    """tf2's ``all_frames_as_yaml()`` as {child frame: its fields} ({} for an empty buffer)."""
    frames = yaml.safe_load(frames_yaml) if frames_yaml and frames_yaml.strip() else None
    return frames if isinstance(frames, dict) else {}


def chain(frames: Dict[str, dict], frame: str) -> Iterator[str]:
    """``frame`` and its ancestors that have a parent in the buffer (the root has none)."""
    seen = set()
    while frame in frames and frame not in seen:
        seen.add(frame)
        yield frame
        frame = str(frames[frame].get('parent', '')).strip("'")


def before_history(frames_yaml: str, source_frame: str, target_frame: str, stamp_s: float,
                   cache_s: float = 10.0, margin_s: float = 1.0) -> bool:
    """True when ``stamp_s`` is older than the first transform this buffer holds of a frame on the
    way from ``source_frame`` to ``target_frame`` while that frame's history is still shorter than
    the cache (``cache_s`` - ``margin_s``): the node had not yet heard of it, and never will.
    Static transforms (oldest 0) never make it true."""
    frames = parse_frames(frames_yaml)
    for name in set(chain(frames, source_frame)) | set(chain(frames, target_frame)):
        fields = frames[name]
        try:
            oldest_s = float(fields.get('oldest_transform', 0.0))
            length_s = float(fields.get('buffer_length', 0.0))
        except (TypeError, ValueError):
            continue
        if oldest_s > 0.0 and stamp_s < oldest_s and length_s < cache_s - margin_s:
            return True
    return False
