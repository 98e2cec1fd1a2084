"""A node's health on /diagnostics, with Debian's diagnostic_updater (python3-diagnostic-updater).

    health = NodeHealth()                                    # hardware id: the node's name
    camera = health.stream('camera', 'image on /camera/rgb/image_raw', timeout_s=1.0)
    ...  camera.tick(rospy.get_time())                       # in the image callback
    health.task('detector', fps, latency, nobody)            # monitors or functions now_s -> Report

Every `period_s` the tasks run and one DiagnosticArray is published, each status named
'<node>: <task>' (diagnostic_updater's convention), which launch/diagnostics.launch's
diagnostic_aggregator groups into /diagnostics_agg. The monitors are follower_nav.health's.
The timer restarts when the clock jumps backwards (rospy's default timer would die).
"""
import rospy
import diagnostic_updater

from follower_nav.health import StreamMonitor, report_of


class NodeHealth:
    def __init__(self, period_s: float = 1.0, hardware_id: str = ''):
        self.updater = diagnostic_updater.Updater()
        self.updater.setHardwareID(hardware_id or rospy.get_name().lstrip('/'))
        self.timer = rospy.Timer(rospy.Duration(period_s), self._publish, reset=True)

    def task(self, name, *sources):
        """A DiagnosticStatus '<node>: name' with the worst of the sources' reports."""
        def run(stat):
            report = report_of(sources, rospy.get_time())
            stat.summary(report.level, report.message)
            for key, value in report.values:
                stat.add(key, value)
            return stat
        self.updater.add(name, run)

    def stream(self, name, what, timeout_s, min_rate_hz=0.0):
        """A StreamMonitor reported as its own task; call .tick(rospy.get_time()) per message."""
        monitor = StreamMonitor(what, timeout_s, min_rate_hz)
        self.task(name, monitor)
        return monitor

    def _publish(self, _event):
        try:
            self.updater.force_update()
        except rospy.ROSException:      # shutting down
            pass
