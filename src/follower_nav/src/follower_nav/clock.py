"""Noticing the clock jump back (a bag played again, a simulator restarted), without ROS.

    watch = ClockWatch()
    jump_s = watch.jumped_back(rospy.get_time())   # > 0 once, when the clock went back that far

Nodes then forget what belongs to the old timeline (tf buffers, queued frames, histories);
rospy's own tf2 listener clears its buffer too, but only when a transform arrives after the
jump, and a buffer holding newer (pre-jump) data refuses the new timeline's as too old.
"""

JUMP_S = 0.05   # going back by more than this is a jump, not float noise between threads


class ClockWatch:
    def __init__(self, jump_s: float = JUMP_S):
        self.jump_s = jump_s
        self.latest_s = None

    def jumped_back(self, now_s: float) -> float:
        """How far the clock went back since the latest time seen (0.0 when it did not)."""
        jump = 0.0
        if self.latest_s is not None and now_s < self.latest_s - self.jump_s:
            jump = self.latest_s - now_s
            self.latest_s = now_s
        elif self.latest_s is None or now_s > self.latest_s:
            self.latest_s = now_s
        return jump


class NewestStamp:
    """The newest stamp of one input stream: whether a message is newer than it, cheaply, before
    the message's work is done. A duplicated or out-of-order message (a burst, a driver resending)
    is not: its costmap update, tf lookup or prediction step would redo work for data already used
    (or older), at the CPU cost of every other node. After the clock jumped back (the newest stamp
    ahead of the clock) a new order starts. A zero stamp (unstamped data) is always taken.

    Only a message that was used should be taken (`take`): a malformed one stamped ahead of the
    real ones (a NaN scan stamped now, the real scan of 20 ms ago still on its way) must not hide
    them."""

    def __init__(self, jump_s: float = JUMP_S):
        self.jump_s = jump_s
        self.newest_s = None
        self.skipped = 0        # messages not newer, for the node's throttled word

    def fresh(self, stamp_s: float, now_s: float) -> bool:
        """Whether a message stamped stamp_s is newer than the newest one taken (counts a skip)."""
        if stamp_s <= 0.0 or self.newest_s is None or self.newest_s > now_s + self.jump_s:
            return True
        if stamp_s <= self.newest_s:
            self.skipped += 1
            return False
        return True

    def take(self, stamp_s: float) -> None:
        """The message stamped stamp_s was used: later ones must be newer."""
        if stamp_s > 0.0:
            self.newest_s = stamp_s

    def newer(self, stamp_s: float, now_s: float) -> bool:
        """fresh(), and take it if so."""
        if not self.fresh(stamp_s, now_s):
            return False
        self.take(stamp_s)
        return True

    def forget(self):
        self.newest_s = None
