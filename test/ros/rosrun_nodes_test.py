#!/usr/bin/python3
"""rostest: `rosrun <package> <node>` starts every node of both packages, with stdin closed.

For each executable in person_follower's nodes/ and in follower_nav's (rosrun follower_nav move_base):
rosrun runs with stdin from /dev/null (an interactive menu of
several candidates would read EOF and fail), the node must register with the master as
/rosrun_<node> within STARTUP_LIMIT_S, and the registered process must be the one rosrun
was started as (rosrun execs the devel relay, which runs the node in the same process).
"""
import os
import signal
import subprocess
import tempfile
import time
import unittest
from xmlrpc.client import ServerProxy

import rosgraph
import rospkg
import rospy
import rostest

STARTUP_LIMIT_S = 90.0           # python + OpenCV + scikit-learn imports on a loaded 2-core machine
ARGS = {'map_server': ['$PKG/maps/lab_corridor.yaml']}   # $PKG: person_follower's folder (its maps)
PACKAGES = ('person_follower', 'follower_nav')


class RosrunNodesTest(unittest.TestCase):
    def setUp(self):
        rospy.init_node('rosrun_nodes_test')
        rospack = rospkg.RosPack()
        self.package = rospack.get_path('person_follower')
        self.master = rosgraph.Master('/rosrun_nodes_test')
        self.nodes = []             # (package, node)
        for package in PACKAGES:
            folder = os.path.join(rospack.get_path(package), 'nodes')
            self.nodes += [(package, n) for n in sorted(os.listdir(folder))
                           if os.access(os.path.join(folder, n), os.X_OK)]

    def start(self, package, node, log):
        name = 'rosrun_' + node
        args = [a.replace('$PKG', self.package) for a in ARGS.get(node, [])]
        proc = subprocess.Popen(['rosrun', package, node, '__name:=' + name] + args,
                                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)
        deadline = time.monotonic() + STARTUP_LIMIT_S
        uri = None
        while time.monotonic() < deadline and proc.poll() is None and uri is None:
            try:
                uri = self.master.lookupNode('/' + name)
            except rosgraph.MasterError:
                time.sleep(0.2)
        return proc, uri

    @staticmethod
    def wait_until_set_up(uri, quiet_s=1.5, limit_s=30.0):
        """Wait until the node's publications stop changing: its constructor has run. (A SIGINT
        that lands while rospy is inside a call to the master deadlocks rospy's shutdown.)"""
        node = ServerProxy(uri)
        last, stable_since = None, time.monotonic()
        deadline = time.monotonic() + limit_s
        while time.monotonic() < deadline:
            try:
                topics = sorted(t for t, _ in node.getPublications('/rosrun_nodes_test')[2])
            except OSError:
                return
            if topics != last:
                last, stable_since = topics, time.monotonic()
            elif time.monotonic() - stable_since >= quiet_s:
                return
            time.sleep(0.1)

    def test_every_node_starts_with_rosrun(self):
        problems = []
        self.assertIn(('follower_nav', 'move_base'), self.nodes)
        for package, node in self.nodes:
            with tempfile.TemporaryFile(mode='w+') as log:
                started = time.monotonic()
                proc, uri = self.start(package, node, log)
                try:
                    if uri is None:
                        log.seek(0)
                        problems.append('%s: not registered (%s): %s' % (
                            node, 'exited %s' % proc.returncode if proc.poll() is not None else 'timeout',
                            log.read()[-600:]))
                        continue
                    pid = ServerProxy(uri).getPid('/rosrun_nodes_test')[2]
                    if pid != proc.pid:
                        problems.append('%s: registered by pid %s, rosrun was %s' % (node, pid, proc.pid))
                    self.wait_until_set_up(uri)
                    print('rosrun %s %s: registered and set up in %.1f s' % (package, node, time.monotonic() - started),
                          flush=True)
                finally:
                    if proc.poll() is None:
                        os.killpg(proc.pid, signal.SIGINT)
                        try:
                            proc.wait(20.0)
                        except subprocess.TimeoutExpired:
                            os.killpg(proc.pid, signal.SIGKILL)
                            proc.wait()
                print('rosrun %s %s: stopped %.1f s after the start' % (package, node, time.monotonic() - started),
                      flush=True)
                log.seek(0)
                text = log.read()
                if 'non-unique' in text or 'pick one' in text:
                    problems.append('%s: rosrun offered a menu: %s' % (node, text[:400]))
        self.assertEqual(problems, [], '\n'.join(problems))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'rosrun_nodes', RosrunNodesTest)
