"""What every node's tf2 lookups catch.

A lookup fails for want of a transform (LookupException, ConnectivityException), for a stamp
outside the buffer (ExtrapolationException), after its timeout (TimeoutException) and for an
invalid frame name: a message whose header has an empty or malformed frame_id raises
InvalidArgumentException. All of them are bad or early data, to be logged (throttled) and
skipped, never a traceback out of a callback; they share tf2's TransformException.
"""
import tf2_ros

TF_ERRORS = (tf2_ros.TransformException,)
