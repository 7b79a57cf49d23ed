"""package.xml declares what the code imports: every module the package and its launch file import has its
exec_depend (rosdep key), every one only the tests import its test_depend; and the LICENSE it names is there.
Read from the sources (ast), so a new import without its dependency fails here."""

import ast
import sys
import xml.etree.ElementTree as ElementTree
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# Top-level module -> rosdep key. A module missing here fails the test: add it here and to package.xml.
ROSDEP_KEYS = {
    'numpy': 'python3-numpy', 'yaml': 'python3-yaml', 'matplotlib': 'python3-matplotlib',
    'pytest': 'python3-pytest',
    **{name: name for name in ('rclpy', 'ament_index_python', 'launch', 'launch_ros', 'builtin_interfaces',
                               'rcl_interfaces', 'lifecycle_msgs', 'diagnostic_msgs', 'geometry_msgs', 'sensor_msgs',
                               'std_msgs', 'trajectory_msgs', 'visualization_msgs', 'rosgraph_msgs')},
}
# The package itself, and the tests' own helper modules (test/*.py, found next to their importers).
OWN = {'pm_dynamics'} | {path.stem for path in (ROOT / 'test').rglob('*.py')}


def imported_modules(paths):
    modules = set()
    for path in paths:
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                modules |= {alias.name.split('.')[0] for alias in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0:
                modules.add(node.module.split('.')[0])
    return {m for m in modules if m not in sys.stdlib_module_names and m not in OWN}


def declared(kind):
    return {element.text for element in ElementTree.parse(ROOT / 'package.xml').getroot().iter(kind)}


def rosdep_keys(modules):
    unknown = sorted(m for m in modules if m not in ROSDEP_KEYS)
    assert not unknown, f'imported but not in ROSDEP_KEYS (nor package.xml): {unknown}'
    return {ROSDEP_KEYS[m] for m in modules}


def test_every_module_the_package_imports_is_an_exec_depend():
    package = imported_modules(list((ROOT / 'pm_dynamics').rglob('*.py')) + list((ROOT / 'launch').glob('*.py')))
    assert {'rclpy', 'numpy', 'launch_ros', 'visualization_msgs'} <= package   # the scan works
    missing = rosdep_keys(package) - declared('exec_depend')
    assert not missing, f'package.xml lacks <exec_depend> for {sorted(missing)}'


def test_every_module_only_the_tests_import_is_a_test_depend():
    package = imported_modules(list((ROOT / 'pm_dynamics').rglob('*.py')) + list((ROOT / 'launch').glob('*.py')))
    tests = imported_modules((ROOT / 'test').rglob('*.py')) - package
    assert 'pytest' in tests
    missing = rosdep_keys(tests) - declared('test_depend') - declared('exec_depend')
    assert not missing, f'package.xml lacks <test_depend> for {sorted(missing)}'


def test_the_license_is_the_one_package_xml_and_setup_py_name():
    assert declared('license') == {'Apache-2.0'}
    assert 'Apache License' in (ROOT / 'LICENSE').read_text() and 'Version 2.0' in (ROOT / 'LICENSE').read_text()
    assert "license='Apache-2.0'" in (ROOT / 'setup.py').read_text()
