"""The sha256 of a file, shared by the build tools (build_sprites.py, build_ssd_graph.py)."""
import hashlib


def sha256_of(path):
    """Hex sha256 of the file at path, read in 1 MiB chunks."""
    digest = hashlib.sha256()
    with open(path, 'rb') as f:
        for chunk in iter(lambda: f.read(1 << 20), b''):
            digest.update(chunk)
    return digest.hexdigest()
