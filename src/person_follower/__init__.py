"""person_follower: person following with target recovery by online trajectory prediction."""
# The generated messages live in the workspace's devel (or install) space under the
# same package name: let every person_follower folder on sys.path join this package.
from pkgutil import extend_path

__path__ = extend_path(__path__, __name__)
