"""follower_nav is a catkin package of its own that depends on no person_follower module (issue 15,
item 3): its manifest, modules, nodes, launch files and tests name person_follower nowhere but in
prose, and its modules import without person_follower on the path."""
import ast
import glob
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))   # src/follower_nav
SOURCES = (sorted(glob.glob(os.path.join(ROOT, 'src', 'follower_nav', '*.py')))
           + sorted(glob.glob(os.path.join(ROOT, 'nodes', '*')))
           + sorted(glob.glob(os.path.join(ROOT, 'test', '*', '*.py'))))


def imported_modules(path):
    with open(path) as f:
        tree = ast.parse(f.read(), path)
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            yield from (alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            yield node.module


def test_the_manifest_names_the_package_and_no_person_follower_dependency():
    manifest = ET.parse(os.path.join(ROOT, 'package.xml')).getroot()
    assert manifest.find('name').text == 'follower_nav'
    depends = {e.text for e in manifest if e.tag.endswith('depend')}
    assert 'person_follower' not in depends and {'rospy', 'nav_msgs', 'move_base_msgs'} <= depends


def test_no_module_node_or_test_imports_person_follower():
    assert len(SOURCES) > 20
    found = [(os.path.relpath(path, ROOT), module) for path in SOURCES for module in imported_modules(path)
             if module.split('.')[0] == 'person_follower']
    assert not found, found


def test_launch_files_use_only_follower_nav_and_ros():
    problems = []
    for path in glob.glob(os.path.join(ROOT, 'launch', '*.launch')):
        for element in ET.parse(path).iter():      # comments are not elements: an example may name others
            for name, value in element.attrib.items():
                if 'person_follower' in value:
                    problems.append('%s: <%s %s="%s">' % (os.path.basename(path), element.tag, name, value))
    assert not problems, problems


def test_every_module_imports_with_only_follower_nav_on_the_path(tmp_path):
    modules = [os.path.splitext(os.path.basename(p))[0]
               for p in glob.glob(os.path.join(ROOT, 'src', 'follower_nav', '*.py'))]
    script = ('import sys; sys.path[:] = [p for p in sys.path if "person_follower" not in p]; sys.path.insert(0, %r)\n'
              'import importlib\nfor m in %r:\n    importlib.import_module("follower_nav." + m)\n'
              'assert "person_follower" not in sys.modules\n') % (os.path.join(ROOT, 'src'), sorted(modules))
    result = subprocess.run([sys.executable, '-c', script], capture_output=True, text=True, cwd=str(tmp_path),
                            timeout=120)
    assert result.returncode == 0, result.stderr[-2000:]
