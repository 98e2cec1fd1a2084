"""Protobuf text format, and TensorFlow GraphDefs written in it (no TensorFlow needed).

A message is a list of ``[field, value]`` pairs, where value is a raw token (a str,
quotes included, so numbers and enums round-trip exactly) or a nested message (a list).
``parse_message``/``format_message`` read and write any text-format message;
``Node``, ``parse_text_graph`` and ``format_text_graph`` view a GraphDef
(``cv2.dnn.writeTextGraph``'s output) as a list of nodes with their inputs and
attributes; ``attr_value`` builds an AttrValue from a Python value.
"""
import re
from dataclasses import dataclass, field

_TOKEN = re.compile(r'"(?:[^"\\]|\\.)*"|[{}:]|[^\s{}:"]+')


def parse_message(text):
    """Parse protobuf text format into nested [field, value] lists (raw tokens kept)."""
    tokens = _TOKEN.findall(text)
    stack = [[]]
    i = 0
    while i < len(tokens):
        token = tokens[i]
        if token == '}':
            if len(stack) == 1:
                raise ValueError('unbalanced "}" in text graph')
            stack.pop()
            i += 1
            continue
        if i + 1 >= len(tokens):
            raise ValueError('text graph ends after field %r' % token)
        if tokens[i + 1] == '{':
            child = []
            stack[-1].append([token, child])
            stack.append(child)
            i += 2
        elif tokens[i + 1] == ':' and i + 2 < len(tokens):
            if tokens[i + 2] == '{':  # "field: { ... }" is also valid text format
                child = []
                stack[-1].append([token, child])
                stack.append(child)
            else:
                stack[-1].append([token, tokens[i + 2]])
            i += 3
        else:
            raise ValueError('unexpected token %r after field %r' % (tokens[i + 1], token))
    if len(stack) != 1:
        raise ValueError('unbalanced "{" in text graph')
    return stack[0]


def format_message(message, indent=0):
    """Lines of text format for a message (two spaces per nesting level)."""
    lines = []
    pad = '  ' * indent
    for key, value in message:
        if isinstance(value, list):
            lines.append('%s%s {' % (pad, key))
            lines.extend(format_message(value, indent + 1))
            lines.append('%s}' % pad)
        else:
            lines.append('%s%s: %s' % (pad, key, value))
    return lines


def quote(text):
    """A str as a quoted, escaped text-format token."""
    return '"%s"' % text.replace('\\', '\\\\').replace('"', '\\"')


def unquote(token):
    """The str of a quoted token (other tokens unchanged)."""
    return token[1:-1].replace('\\"', '"').replace('\\\\', '\\') if token.startswith('"') else token


def fields(message, key):
    """Every value of field `key` in a message, in order."""
    return [value for k, value in message if k == key]


def format_number(value):
    """A bool, int or float as a text-format token."""
    if isinstance(value, bool):
        return 'true' if value else 'false'
    if isinstance(value, int):
        return str(value)
    return repr(float(value))


def attr_value(value):
    """An AttrValue message for a Python value (bool, int, float, str, or list -> tensor)."""
    if isinstance(value, bool):
        return [['b', format_number(value)]]
    if isinstance(value, int):
        return [['i', str(value)]]
    if isinstance(value, float):
        return [['f', format_number(value)]]
    if isinstance(value, str):
        return [['s', quote(value)]]
    if isinstance(value, (list, tuple)) and value:
        if all(isinstance(v, int) and not isinstance(v, bool) for v in value):
            dtype, field_name = 'DT_INT32', 'int_val'
        elif all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
            dtype, field_name = 'DT_FLOAT', 'float_val'
            value = [float(v) for v in value]
        else:
            raise TypeError('tensor attribute needs all ints or all floats: %r' % (value,))
        tensor = [['dtype', dtype], ['tensor_shape', [['dim', [['size', str(len(value))]]]]]]
        tensor += [[field_name, format_number(v)] for v in value]
        return [['tensor', tensor]]
    raise TypeError('unsupported attribute value %r' % (value,))


@dataclass
class Node:
    """One NodeDef: name, op, inputs and attributes (key -> AttrValue message)."""
    name: str
    op: str
    inputs: list = field(default_factory=list)
    attrs: dict = field(default_factory=dict)

    def set_attr(self, key, value):
        self.attrs[key] = attr_value(value)

    def to_message(self):
        message = [['name', quote(self.name)], ['op', quote(self.op)]]
        message += [['input', quote(name)] for name in self.inputs]
        message += [['attr', [['key', quote(key)], ['value', value]]] for key, value in self.attrs.items()]
        return message

    @classmethod
    def from_message(cls, message):
        node = cls(name=unquote(fields(message, 'name')[0]), op=unquote(fields(message, 'op')[0]))
        node.inputs = [unquote(v) for v in fields(message, 'input')]
        for attr in fields(message, 'attr'):
            node.attrs[unquote(fields(attr, 'key')[0])] = fields(attr, 'value')[0]
        return node

    def scalar_value(self):
        """The value of a scalar Const node (float or int), or None."""
        value = self.attrs.get('value')
        tensors = fields(value, 'tensor') if value else []
        if not tensors:
            return None
        for key in ('float_val', 'int_val'):
            found = fields(tensors[0], key)
            if len(found) == 1:
                return float(found[0]) if key == 'float_val' else int(found[0])
        return None

    def tensor_dims(self):
        """Dims of a Const node's tensor_shape, [] when absent."""
        value = self.attrs.get('value')
        tensors = fields(value, 'tensor') if value else []
        shapes = fields(tensors[0], 'tensor_shape') if tensors else []
        if not shapes:
            return []
        return [int(fields(dim, 'size')[0]) for dim in fields(shapes[0], 'dim')]


def parse_text_graph(text):
    """Return (nodes, other top-level fields) of a GraphDef in text format."""
    nodes, others = [], []
    for key, value in parse_message(text):
        if key == 'node':
            nodes.append(Node.from_message(value))
        else:
            others.append([key, value])
    return nodes, others


def format_text_graph(nodes, others=()):
    message = [['node', node.to_message()] for node in nodes] + list(others)
    return '\n'.join(format_message(message)) + '\n'
