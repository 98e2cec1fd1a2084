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
        """Start `rosrun package node` with stdin closed; return the process."""
        args = [a.replace('$PKG', self.package) for a in ARGS.get(node, [])]
        return subprocess.Popen(['rosrun', package, node, '__name:=rosrun_' + node] + args,
                                stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT,
                                start_new_session=True)

    def wait_registered(self, node, proc, deadline):
        """The node's URI once it is registered as /rosrun_<node>, or None when it exits or the deadline passes."""
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                return self.master.lookupNode('/rosrun_' + node)
            except rosgraph.MasterError:
                time.sleep(0.2)
        return None

    @staticmethod
    def stop_all(procs, limit_s=20.0):
        """SIGINT every process group at once, then SIGKILL what is still running after limit_s."""
        for proc in procs:
            if proc.poll() is None:
                os.killpg(proc.pid, signal.SIGINT)
        deadline = time.monotonic() + limit_s
        for proc in procs:
            try:
                proc.wait(max(0.0, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                proc.wait()

    @staticmethod
    def wait_until_set_up(uris, quiet_s=1.5, limit_s=30.0):
        """Wait until no node's publications have changed for quiet_s: their constructors have run. (A SIGINT
        that lands while rospy is inside a call to the master deadlocks rospy's shutdown.)"""
        nodes = {uri: ServerProxy(uri) for uri in uris}
        last = {}
        stable_since = time.monotonic()
        deadline = time.monotonic() + limit_s
        while nodes and time.monotonic() < deadline:
            for uri, node in list(nodes.items()):
                try:
                    topics = sorted(t for t, _ in node.getPublications('/rosrun_nodes_test')[2])
                except OSError:         # the node has gone: nothing left to wait for
                    del nodes[uri]
                    continue
                if topics != last.get(uri):
                    last[uri], stable_since = topics, time.monotonic()
            if time.monotonic() - stable_since >= quiet_s:
                return
            time.sleep(0.1)

    def test_every_node_starts_with_rosrun(self):
        # All nodes start at once (each one's check is independent of the others; one at a time took 31 s of
        # CI for ten 3 s start-ups). The deadline is common: STARTUP_LIMIT_S covers the imports of all of them.
        problems = []
        self.assertIn(('follower_nav', 'move_base'), self.nodes)
        started = time.monotonic()
        running = []                # (package, node, process, log)
        try:
            for package, node in self.nodes:
                log = tempfile.TemporaryFile(mode='w+')
                running.append((package, node, self.start(package, node, log), log))
            deadline = started + STARTUP_LIMIT_S
            uris = []
            for package, node, proc, log in running:
                uri = self.wait_registered(node, proc, deadline)
                if uri is None:
                    log.seek(0)
                    problems.append('%s: not registered (%s): %s' % (
                        node, 'exited %s' % proc.returncode if proc.poll() is not None else 'timeout',
                        log.read()[-600:]))
                    continue
                pid = ServerProxy(uri).getPid('/rosrun_nodes_test')[2]
                if pid != proc.pid:
                    problems.append('%s: registered by pid %s, rosrun was %s' % (node, pid, proc.pid))
                print('rosrun %s %s: registered %.1f s after the start' % (package, node, time.monotonic() - started),
                      flush=True)
                uris.append(uri)
            self.wait_until_set_up(uris)
            print('all set up %.1f s after the start' % (time.monotonic() - started), flush=True)
        finally:
            self.stop_all([proc for _, _, proc, _ in running])
            for package, node, proc, log in running:
                log.seek(0)
                text = log.read()
                log.close()
                if 'non-unique' in text or 'pick one' in text:
                    problems.append('%s: rosrun offered a menu: %s' % (node, text[:400]))
            print('all stopped %.1f s after the start' % (time.monotonic() - started), flush=True)
        self.assertEqual(problems, [], '\n'.join(problems))


if __name__ == '__main__':
    rostest.rosrun('person_follower', 'rosrun_nodes', RosrunNodesTest)
