"""A node's subscriber callback may run as soon as the subscriber exists (a latched /map at once),
while __init__ is still running. Every attribute a callback reads must therefore be set before
the subscriber is made. Session 19's CI: move_base made its action server after subscribing to the
map, the latched map came first, on_map raised AttributeError and the server never started.

Checked from the nodes' source (ast): for each `rospy.Subscriber(..., self.<callback>, ...)` in a
class's __init__, the `self.<name>` attributes read directly in that callback (one level: not
through the methods it calls) must not be first assigned later in __init__.
"""
import ast
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
NODES = sorted(p for p in list((ROOT / 'nodes').iterdir()) + list((ROOT / 'src/follower_nav/nodes').iterdir())
               if p.is_file() and p.read_text(errors='replace').startswith('#!/usr/bin/python3'))


def _self_attribute(node):
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == 'self':
        return node.attr
    return None


def _is_subscriber(call):
    func = call.func
    return isinstance(func, ast.Attribute) and func.attr == 'Subscriber'


def _subscribed_callbacks(call):
    return [name for name in map(_self_attribute, list(call.args) + [k.value for k in call.keywords]) if name]


def _source_position(node):
    return (node.lineno, node.col_offset)


def _first_assignments(nodes):
    """Attribute name -> source position (line, column) of its first assignment in __init__."""
    first = {}
    for node in sorted((n for n in nodes if hasattr(n, 'lineno')), key=_source_position):
        if isinstance(node, (ast.Assign, ast.AnnAssign, ast.AugAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            for target in targets:
                for leaf in ast.walk(target):
                    name = _self_attribute(leaf)
                    if name and isinstance(leaf.ctx, ast.Store):
                        first.setdefault(name, _source_position(node))
    return first


def start_order_violations(source):
    """[(callback, attribute)] read by a subscriber's callback but assigned after the subscriber."""
    violations = []
    for cls in (n for n in ast.walk(ast.parse(source)) if isinstance(n, ast.ClassDef)):
        methods = {f.name: f for f in cls.body if isinstance(f, ast.FunctionDef)}
        init = methods.get('__init__')
        if init is None:
            continue
        nodes = list(ast.walk(init))
        assigned_at = _first_assignments(nodes)
        for node in nodes:
            if not (isinstance(node, ast.Call) and _is_subscriber(node)):
                continue
            subscribed_at = _source_position(node)
            for callback in _subscribed_callbacks(node):
                if callback not in methods:
                    continue
                read = {_self_attribute(n) for n in ast.walk(methods[callback])
                        if isinstance(n, ast.Attribute) and isinstance(n.ctx, ast.Load)}
                violations += [(callback, name) for name in sorted(read - {None})
                               if assigned_at.get(name, (0, 0)) > subscribed_at]
    return violations


def test_the_check_finds_an_attribute_made_after_its_subscriber():
    late = (
        "class Node:\n"
        "    def __init__(self):\n"
        "        self.lock = 1\n"
        "        rospy.Subscriber('map', OccupancyGrid, self.on_map, queue_size=1)\n"
        "        self.server_started = False\n"
        "    def on_map(self, msg):\n"
        "        with self.lock:\n"
        "            if not self.server_started:\n"
        "                self.server_started = True\n")
    assert start_order_violations(late) == [('on_map', 'server_started')]
    early = late.replace("        self.server_started = False\n", "").replace(
        "        self.lock = 1\n", "        self.lock = 1\n        self.server_started = False\n")
    assert start_order_violations(early) == []


def test_the_nodes_are_found():
    names = {p.name for p in NODES}
    assert {'move_base', 'trajectory_predictor', 'follower_controller', 'target_identifier'} <= names


@pytest.mark.parametrize('node', NODES, ids=lambda p: p.name)
def test_every_callback_reads_only_what_exists_when_it_is_subscribed(node):
    assert start_order_violations(node.read_text()) == []
