"""Nothing under data/ is tracked by git.

data/ holds what `make setup` builds or fetches (the sprite library, data sets); a worktree's
data/sprites is often a local symlink to another clone's library. Session 9 committed that symlink
twice (4e4413d, f390684): the second landing replaced the main clone's library by a link to itself
and would have pointed a fresh clone at a path that does not exist. `git ls-files` reads the index,
so this fails as soon as something under data/ is staged, before it is committed.
"""
import os
import subprocess

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def git(*args):
    return subprocess.run(['git', '-C', ROOT] + list(args), capture_output=True, text=True, timeout=30)


is_checkout = pytest.mark.skipif(git('rev-parse', '--git-dir').returncode != 0,
                                 reason='not a git checkout (an installed or exported tree)')


@is_checkout
def test_nothing_under_data_is_staged_or_tracked():
    staged = git('ls-files', '--', 'data')
    assert staged.returncode == 0, staged.stderr
    assert staged.stdout.split() == [], ('tracked or staged under data/ (git rm --cached it; data/ is built by '
                                         'make setup): %s' % staged.stdout.split())


@is_checkout
def test_nothing_under_data_is_in_the_commit():
    committed = git('ls-tree', '-r', '--name-only', 'HEAD', '--', 'data')
    assert committed.returncode == 0, committed.stderr
    assert committed.stdout.split() == [], 'committed under data/: %s' % committed.stdout.split()
