"""`rosrun person_follower <node>` finds exactly one executable, with no menu, in every layout.

rosrun (Debian's /usr/bin/rosrun) lists every executable file of that name found by
`find -L` under the package directory and the catkin libexec/share directories; two or
more (other than a devel relay and its source) give an interactive menu that reads stdin.
`rosrun --prefix echo` prints the path it would run instead of running it, so these tests
need no master. Layouts: the one `make setup` builds (the workspace next to the clone,
.ws/devel/setup.bash in the clone sourcing it), and a standard catkin workspace holding the
clone in its src/ (the clone then contains make setup's .ws/ as well).
"""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NODES = sorted(name for name in os.listdir(os.path.join(ROOT, 'nodes'))
               if os.access(os.path.join(ROOT, 'nodes', name), os.X_OK))


def rosrun_resolves(node, env):
    """(exit status, stdout lines, stderr) of `rosrun --prefix echo person_follower node`, stdin closed."""
    proc = subprocess.run(['/usr/bin/rosrun', '--prefix', 'echo', 'person_follower', node],
                          stdin=subprocess.DEVNULL, capture_output=True, text=True, env=env, timeout=60)
    return proc.returncode, proc.stdout.split(), proc.stderr


def test_every_node_is_found():
    assert {'person_detector', 'target_identifier', 'trajectory_predictor', 'follower_controller',
            'move_base', 'localizer', 'map_server', 'simulator'} <= set(NODES)


def test_clone_holds_no_build_products():
    """Nothing under the package directory may be a second executable of a node's name."""
    found = []
    for directory, subdirs, files in os.walk(ROOT):
        subdirs[:] = [d for d in subdirs if d != '.git']
        if os.path.relpath(directory, ROOT) == 'nodes':
            continue
        found += [os.path.join(directory, f) for f in files
                  if f in NODES and os.access(os.path.join(directory, f), os.X_OK)]
    assert not found, ('executables named like nodes inside the package (an old in-package workspace? '
                       'run make setup): %s' % found)


@pytest.mark.skipif(not os.environ.get('CMAKE_PREFIX_PATH'), reason='needs the sourced workspace')
def test_sourced_workspace_runs_the_devel_relay():
    """The layout in use (make setup's, or the user's): one path per node, catkin's devel relay
    (or the node's own file, for a node added since the workspace was last built)."""
    libexec = subprocess.run(['catkin_find', '--without-underlays', '--libexec', 'person_follower'],
                             capture_output=True, text=True).stdout.split()
    package = subprocess.run(['rospack', 'find', 'person_follower'], capture_output=True, text=True).stdout.strip()
    if not libexec or not package:
        pytest.skip('person_follower is not in the sourced workspace')
    for node in NODES:
        status, lines, stderr = rosrun_resolves(node, dict(os.environ))
        assert status == 0 and len(lines) == 1, (node, lines, stderr)
        assert lines[0] in (os.path.join(libexec[0], node), os.path.join(package, 'nodes', node)), (node, lines)
        assert 'loop' not in stderr, stderr


def test_standard_catkin_workspace(tmp_path):
    """A catkin workspace with the clone linked into src/ and a devel space of relays."""
    src = tmp_path / 'ws' / 'src'
    devel = tmp_path / 'ws' / 'devel'
    src.mkdir(parents=True)
    os.symlink(ROOT, str(src / 'person_follower'))
    libexec = devel / 'lib' / 'person_follower'
    libexec.mkdir(parents=True)
    (devel / '.catkin').write_text(str(src))
    for node in NODES:
        relay = libexec / node
        relay.write_text('#!/bin/sh\nexec %s "$@"\n' % os.path.join(str(src), 'person_follower', 'nodes', node))
        relay.chmod(0o755)
    env = {'PATH': '/usr/bin:/bin', 'ROS_PACKAGE_PATH': str(src), 'CMAKE_PREFIX_PATH': str(devel),
           'HOME': str(tmp_path), 'ROS_HOME': str(tmp_path / 'ros')}
    for node in NODES:
        status, lines, stderr = rosrun_resolves(node, env)
        assert status == 0 and lines == [str(libexec / node)], (node, lines, stderr)
        assert 'loop' not in stderr, stderr
