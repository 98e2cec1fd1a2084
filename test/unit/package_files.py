"""Where a node's files are in the two catkin packages: person_follower (this repository) and
follower_nav (src/follower_nav, its own package with the navigation nodes), for the units that
read a node's YAML or its source."""
import os

from follower_nav.config_files import NODES as NAV_NODES

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
NAV_ROOT = os.path.join(ROOT, 'src', 'follower_nav')


def package_root(node):
    """The folder of the package whose nodes/ holds ``node``."""
    return NAV_ROOT if node in NAV_NODES else ROOT


def config_path(node):
    """config/<node>.yaml of the node's package."""
    return os.path.join(package_root(node), 'config', node + '.yaml')


def node_path(node):
    """nodes/<node> of the node's package."""
    return os.path.join(package_root(node), 'nodes', node)


def load_node_module(node, module_name=None):
    """Import nodes/<node> (a script without .py) as a module, for units of its node class."""
    import importlib.machinery
    import importlib.util
    loader = importlib.machinery.SourceFileLoader(module_name or node + '_node', node_path(node))
    spec = importlib.util.spec_from_loader(loader.name, loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module
