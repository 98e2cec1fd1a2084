"""Where follower_nav's parameter files are: config/<node>.yaml of the follower_nav package, one per
node (map_server, localizer, move_base, cmd_vel_mux), as its launch/nav.launch loads them."""
import os

CONFIG_DIR = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', '..', 'config'))
NODES = ('map_server', 'localizer', 'move_base', 'cmd_vel_mux')


def config_path(node):
    """config/<node>.yaml of follower_nav (a node of NODES)."""
    if node not in NODES:
        raise ValueError('follower_nav has no node %r (its nodes: %s)' % (node, ', '.join(NODES)))
    return os.path.join(CONFIG_DIR, node + '.yaml')
