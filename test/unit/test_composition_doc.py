"""docs/architecture.md's table of where the paper lives (issue 15, item 8): every file it names
exists, every function, class, constant or key it names is defined there, and every unit test it
cites exists (the units run them). A renamed function or test fails here until the page follows."""
import ast
import glob
import os
import re

import pytest
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOC = os.path.join(ROOT, 'docs', 'architecture.md')
CODE_DIRS = (os.path.join(ROOT, 'src', 'person_follower'), os.path.join(ROOT, 'src', 'follower_nav', 'src'))
TEST_DIRS = (os.path.join(ROOT, 'test', 'unit'), os.path.join(ROOT, 'src', 'follower_nav', 'test', 'unit'))
CONFIG_GLOBS = (os.path.join(ROOT, 'config', '*.yaml'), os.path.join(ROOT, 'src', 'follower_nav', 'config', '*.yaml'))


def paper_rows():
    """(paper, code, tests) of each row of the table under '## Where the paper lives'."""
    with open(DOC) as f:
        text = f.read()
    section = text.split('## Where the paper lives', 1)[1].split('\n## ', 1)[0]
    rows = []
    for line in section.splitlines():
        cells = [c.strip() for c in re.split(r'(?<!\\)\|', line)[1:-1]]
        if len(cells) == 3 and not set(cells[0]) <= set('- ') and cells[0] != 'paper':
            rows.append(tuple(cells))
    return rows


def module_file(name):
    """The one source file named ``name`` ('position.py', 'perception/position.py', 'follower_nav/navigator.py')."""
    found = []
    for top in CODE_DIRS:
        found += [p for p in glob.glob(os.path.join(top, '**', '*.py'), recursive=True)
                  if p.endswith(os.sep + name.replace('/', os.sep))]
    assert len(found) == 1, 'docs/architecture.md names %s: %d files match' % (name, len(found))
    return found[0]


def module_exists(name):
    return any(glob.glob(os.path.join(top, '**', name), recursive=True) for top in CODE_DIRS)


def definitions(path):
    """Names defined in the file: top-level functions, classes and constants, 'Class.method', and
    every attribute and keyword its code names (a field, a model's name string)."""
    with open(path) as f:
        tree = ast.parse(f.read())
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
            if isinstance(node, ast.ClassDef):
                for item in node.body:
                    if isinstance(item, (ast.FunctionDef, ast.AsyncFunctionDef)):
                        names.add('%s.%s' % (node.name, item.name))
                        names.add('.' + item.name)
                    elif isinstance(item, ast.AnnAssign) and isinstance(item.target, ast.Name):
                        names.add(item.target.id)
        elif isinstance(node, (ast.Assign, ast.AnnAssign)):
            for target in (node.targets if isinstance(node, ast.Assign) else [node.target]):
                if isinstance(target, ast.Name):
                    names.add(target.id)
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and re.fullmatch(r'\w+', node.value):
            names.add(node.value)
        elif isinstance(node, ast.arg):
            names.add(node.arg)
    return names


def config_entries():
    out = set()
    for pattern in CONFIG_GLOBS:
        for path in glob.glob(pattern):
            with open(path) as f:
                for key, value in (yaml.safe_load(f) or {}).items():
                    out.add('%s: %s' % (key, value))
    return out


def code_references(cell):
    """[(file, name)] of a code cell: 'file.py: `A`, `B.c`; other.py: `d`', a name
    'module.Class.method' standing for module.py, 'key: value' a configuration entry (file None)."""
    refs = []
    current = None
    for part in re.split(r'(`[^`]*`)', cell):
        if part.startswith('`'):
            name = part.strip('`')
            if ':' in name:
                refs.append((None, name))
                continue
            head, _, rest = name.partition('.')
            if head and head[0].islower() and rest and module_exists(head + '.py'):
                refs.append((head + '.py', rest))          # module.Class.method
            else:
                refs.append((current, name))
        else:
            for match in re.finditer(r'([\w/]+\.py):', part):
                current = match.group(1)
    return refs


def cited_tests(cell):
    """[(test file, test name)] of a tests cell: 'test_a.py::t1, ::t2; test_b.py::t3'."""
    refs, current = [], None
    for match in re.finditer(r'(test_\w+\.py)?::(\w+)', cell):
        current = match.group(1) or current
        refs.append((current, match.group(2)))
    return refs


def test_the_table_has_every_equation_of_the_paper():
    papers = ' '.join(row[0] for row in paper_rows())
    for n in range(1, 12):
        assert re.search(r'eq\. %d\b' % n, papers), 'eq. %d is not in docs/architecture.md' % n
    assert 'Fig. 7' in papers


@pytest.mark.parametrize('row', paper_rows(), ids=lambda row: row[0][:20])
def test_every_function_named_exists_where_the_page_says(row):
    _, code, _ = row
    if code.startswith('not coded'):
        return
    refs = code_references(code)
    assert refs, 'no code named for %s' % row[0]
    entries = config_entries()
    for file_name, name in refs:
        if file_name is None:
            assert name in entries, '%s: no configuration has %r' % (row[0], name)
            continue
        defined = definitions(module_file(file_name))
        assert name in defined, '%s: %s has no %s' % (row[0], file_name, name)


@pytest.mark.parametrize('row', paper_rows(), ids=lambda row: row[0][:20])
def test_every_test_cited_exists(row):
    cited = cited_tests(row[2])
    if row[2] == '—':
        assert row[1].startswith('not coded'), row[0]
        return
    assert cited, 'no test for %s' % row[0]
    for file_name, name in cited:
        paths = [os.path.join(d, file_name) for d in TEST_DIRS if os.path.exists(os.path.join(d, file_name))]
        assert len(paths) == 1, '%s: no %s' % (row[0], file_name)
        with open(paths[0]) as f:
            tree = ast.parse(f.read())
        tests = {node.name for node in tree.body if isinstance(node, ast.FunctionDef)}
        assert name in tests, '%s: %s has no %s' % (row[0], file_name, name)


def test_the_reference_reader_finds_a_stale_name():
    assert code_references('prediction/models.py: `LinearRegressionModel.fit`, `.predict` (`lr`)') == [
        ('prediction/models.py', 'LinearRegressionModel.fit'), ('prediction/models.py', '.predict'),
        ('prediction/models.py', 'lr')]
    assert 'LinearRegressionModel.fits' not in definitions(module_file('prediction/models.py'))
    assert cited_tests('test_a.py::t1, ::t2; test_b.py::t3') == [
        ('test_a.py', 't1'), ('test_a.py', 't2'), ('test_b.py', 't3')]
