#!/usr/bin/python3
"""Check that every parameter in config/*.yaml is documented, and print the README tables.

Each key line must end in a comment `# <unit>, <range>: <meaning>`. Nested mappings
are documented key by key; list items inherit their key's comment.
"""
import argparse
import glob
import os
import re
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
KEY_LINE = re.compile(r'^(?P<indent>\s*)(?P<key>[A-Za-z_][\w]*)\s*:(?P<value>[^#]*)(#\s*(?P<doc>.*))?$')
DOC = re.compile(r'^(?P<unit>[^,]+),\s*(?P<range>.+?):\s+(?P<meaning>\S.*)$')


def parse(path):
    """Return ([(key_path, value, unit, range, meaning)], [problems])."""
    entries, problems, stack = [], [], []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            stripped = line.strip()
            if not stripped or stripped.startswith('#') or stripped.startswith('- '):
                continue
            match = KEY_LINE.match(line.rstrip('\n'))
            if not match:
                continue
            indent = len(match.group('indent'))
            while stack and stack[-1][0] >= indent:
                stack.pop()
            key = '/'.join([k for _, k in stack] + [match.group('key')])
            value = match.group('value').strip()
            doc = (match.group('doc') or '').strip()
            if not value:  # a mapping or a list follows
                stack.append((indent, match.group('key')))
                if not doc:
                    continue
            parsed = DOC.match(doc)
            if not parsed:
                problems.append('%s:%d: parameter %r needs a comment "# unit, range: meaning"'
                                % (os.path.relpath(path, ROOT), number, key))
                continue
            entries.append((key, value, parsed.group('unit').strip(), parsed.group('range').strip(),
                            parsed.group('meaning').strip()))
    return entries, problems


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument('--markdown', action='store_true', help='print the parameter tables')
    args = parser.parse_args()
    all_problems = []
    for path in sorted(glob.glob(os.path.join(ROOT, 'config', '*.yaml'))):
        entries, problems = parse(path)
        all_problems += problems
        if args.markdown:
            print('#### `config/%s`\n' % os.path.basename(path))
            print('| parameter | default | unit | range | meaning |\n| --- | --- | --- | --- | --- |')
            for key, value, unit, rng, meaning in entries:
                print('| `~%s` | `%s` | %s | %s | %s |' % (key, value or '(list)', unit, rng, meaning))
            print()
    for problem in all_problems:
        print(problem, file=sys.stderr)
    return 1 if all_problems else 0


if __name__ == '__main__':
    sys.exit(main())
