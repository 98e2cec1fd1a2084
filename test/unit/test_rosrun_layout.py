"""`rosrun <package> <node>` finds exactly one executable, with no menu, in every layout, for the
nodes of both packages: person_follower's (nodes/) and follower_nav's (src/follower_nav/nodes/).

rosrun (Debian's /usr/bin/rosrun) lists every executable file of that name found by
`find -L` under the package directory and the catkin libexec/share directories; two or
more (other than a devel relay and its source) give an interactive menu that reads stdin.
`rosrun --prefix echo` prints the path it would run instead of running it, so these tests
need no master. Layouts: the one `make setup` builds (the workspace next to the clone,
.ws/devel/setup.bash in the clone sourcing it), and a standard catkin workspace holding the
clone in its src/ and follower_nav linked beside it (the clone then contains make setup's .ws/
as well). catkin and rospack find no package nested in another's folder: follower_nav needs its link.
"""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGES = {'person_follower': ROOT, 'follower_nav': os.path.join(ROOT, 'src', 'follower_nav')}


def executables(folder):
    return sorted(name for name in os.listdir(folder) if os.access(os.path.join(folder, name), os.X_OK))


# (package, node) for every executable in each package's nodes/
NODES = [(package, node) for package, root in sorted(PACKAGES.items())
         for node in executables(os.path.join(root, 'nodes'))]
NODE_NAMES = {node for _, node in NODES}


def rosrun_resolves(package, node, env):
    """(exit status, stdout lines, stderr) of `rosrun --prefix echo package node`, stdin closed."""
    proc = subprocess.run(['/usr/bin/rosrun', '--prefix', 'echo', package, node],
                          stdin=subprocess.DEVNULL, capture_output=True, text=True, env=env, timeout=60)
    return proc.returncode, proc.stdout.split(), proc.stderr


def test_every_node_is_found_in_its_package():
    assert {('person_follower', n) for n in ('person_detector', 'target_identifier', 'trajectory_predictor',
                                             'follower_controller', 'simulator', 'episode_recorder')} <= set(NODES)
    assert {('follower_nav', n) for n in ('move_base', 'localizer', 'map_server', 'cmd_vel_mux')} <= set(NODES)
    assert len(NODE_NAMES) == len(NODES), 'a node name in both packages: %s' % NODES


def test_clone_holds_no_build_products():
    """Nothing under the package directory may be a second executable of a node's name."""
    found = []
    node_folders = {os.path.join(root, 'nodes') for root in PACKAGES.values()}
    for directory, subdirs, files in os.walk(ROOT):
        subdirs[:] = [d for d in subdirs if d != '.git']
        if directory in node_folders:
            continue
        found += [os.path.join(directory, f) for f in files
                  if f in NODE_NAMES and os.access(os.path.join(directory, f), os.X_OK)]
    assert not found, ('executables named like nodes inside the package (an old in-package workspace? '
                       'run make setup): %s' % found)


@pytest.mark.skipif(not os.environ.get('CMAKE_PREFIX_PATH'), reason='needs the sourced workspace')
def test_sourced_workspace_runs_the_devel_relay():
    """The layout in use (make setup's, or the user's): one path per node, catkin's devel relay
    (or the node's own file, for a node added since the workspace was last built)."""
    for name in PACKAGES:
        libexec = subprocess.run(['catkin_find', '--without-underlays', '--libexec', name],
                                 capture_output=True, text=True).stdout.split()
        package = subprocess.run(['rospack', 'find', name], capture_output=True, text=True).stdout.strip()
        if not libexec or not package:
            pytest.skip('%s is not in the sourced workspace' % name)
        for node in (n for p, n in NODES if p == name):
            status, lines, stderr = rosrun_resolves(name, node, dict(os.environ))
            assert status == 0 and len(lines) == 1, (name, node, lines, stderr)
            assert lines[0] in (os.path.join(libexec[0], node), os.path.join(package, 'nodes', node)), (node, lines)
            assert 'loop' not in stderr, stderr


def test_standard_catkin_workspace(tmp_path):
    """A catkin workspace with the clone and follower_nav linked into src/ and a devel space of relays."""
    src = tmp_path / 'ws' / 'src'
    devel = tmp_path / 'ws' / 'devel'
    src.mkdir(parents=True)
    for name, root in PACKAGES.items():
        os.symlink(root, str(src / name))
        (devel / 'lib' / name).mkdir(parents=True)
    (devel / '.catkin').write_text(str(src))
    for name, node in NODES:
        relay = devel / 'lib' / name / node
        relay.write_text('#!/bin/sh\nexec %s "$@"\n' % os.path.join(str(src), name, 'nodes', node))
        relay.chmod(0o755)
    env = {'PATH': '/usr/bin:/bin', 'ROS_PACKAGE_PATH': str(src), 'CMAKE_PREFIX_PATH': str(devel),
           'HOME': str(tmp_path), 'ROS_HOME': str(tmp_path / 'ros')}
    for name, node in NODES:
        status, lines, stderr = rosrun_resolves(name, node, env)
        assert status == 0 and lines == [str(devel / 'lib' / name / node)], (name, node, lines, stderr)
        assert 'loop' not in stderr, stderr
