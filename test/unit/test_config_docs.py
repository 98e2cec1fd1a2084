"""Every parameter in config/ (person_follower's and follower_nav's) is documented with unit, range and meaning."""
import glob
import os
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, 'tools'))
import check_config_docs  # noqa: E402


def test_every_config_file_parses_and_is_documented():
    files = [path for path, _ in check_config_docs.config_files()]
    for folder in (os.path.join(ROOT, 'config'), os.path.join(ROOT, 'src', 'follower_nav', 'config')):
        assert glob.glob(os.path.join(folder, '*.yaml')), 'no config files in %s' % folder
    assert set(files) == set(glob.glob(os.path.join(ROOT, 'config', '*.yaml'))
                             + glob.glob(os.path.join(ROOT, 'src', 'follower_nav', 'config', '*.yaml')))
    for path in files:
        with open(path) as f:
            assert isinstance(yaml.safe_load(f), dict), path
        entries, problems = check_config_docs.parse(path)
        assert not problems, problems
        assert entries, path


def test_checker_rejects_an_undocumented_key(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('good: 1   # m, > 0: a documented key\nbad: 2\n')
    entries, problems = check_config_docs.parse(str(bad))
    assert [e[0] for e in entries] == ['good']
    assert len(problems) == 1 and "'bad'" in problems[0]


def test_readme_parameter_tables_are_up_to_date():
    with open(os.path.join(ROOT, 'README.md')) as f:
        readme = f.read()
    tables, problems = check_config_docs.markdown_tables()
    assert not problems
    assert check_config_docs.readme_with_tables(readme, tables) == readme, \
        'README parameter tables are stale: run tools/check_config_docs.py --update-readme'


def test_docs_parameter_tables_are_up_to_date():
    """docs/perception.md's tables of the detector's and the identifier's parameters are generated too."""
    marked = 0
    for path in check_config_docs.doc_files():
        with open(path) as f:
            text = f.read()
        marked += len(check_config_docs.DOC_BEGIN.findall(text))
        assert check_config_docs.doc_with_tables(text) == text, \
            '%s: parameter tables are stale: run tools/check_config_docs.py --update-readme' % path
    assert marked >= 1
    with open(os.path.join(ROOT, 'docs', 'perception.md')) as f:
        assert '`~occlusion_iou`' in f.read()
