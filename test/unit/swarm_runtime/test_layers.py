"""The layer map (swarm_runtime.LAYERS, described in src/swarm_runtime/__init__.py): every module
of src/ and analysis/ imports package modules of its own layer or the layers below only.

Read from the source with ast, not by importing: absolute and relative imports, at module level
or inside functions, all count. A module's layer is that of its longest matching prefix in
LAYERS. Importing a module by a literal name through ``__import__`` or
``importlib.import_module`` would hide an import from this check, so only
swarm_runtime.node_table (layer 4: it resolves the node table's 'module:Class' strings) may
import package modules by name."""
import ast
import os

from swarm_runtime import LAYERS
from unit import REPO

PACKAGES = sorted({prefix.split('.')[0] for _, prefixes in LAYERS for prefix in prefixes})
DYNAMIC_IMPORTER = 'swarm_runtime.node_table'
DYNAMIC_CALLS = ('__import__', 'import_module')


def package_modules(root):
    """{module name: path} of every Python module of the layered packages in folder ``root``
    (a folder holding package folders, e.g. src/): *.py, and python scripts without the suffix."""
    found = {}
    for package in PACKAGES:
        top = os.path.join(root, package)
        for folder, dirs, files in os.walk(top):
            dirs[:] = sorted(d for d in dirs if d != '__pycache__')
            parts = os.path.relpath(folder, root).split(os.sep)
            for f in sorted(files):
                path = os.path.join(folder, f)
                if f.endswith('.py'):
                    stem = f[:-3]
                elif '.' not in f and _is_python_script(path):
                    stem = f
                else:
                    continue
                found['.'.join(parts if stem == '__init__' else parts + [stem])] = path
    return found


def _is_python_script(path):
    with open(path, 'rb') as f:
        first = f.readline()
    return first.startswith(b'#!') and b'python' in first


def layer_of(module):
    """The layer of ``module`` by its longest prefix in LAYERS (None: in no layer)."""
    best = None
    for layer, prefixes in LAYERS:
        for prefix in prefixes:
            if (module == prefix or module.startswith(prefix + '.')) and (best is None or len(prefix) > len(best[1])):
                best = (layer, prefix)
    return best and best[0]


def _in_packages(name):
    return name.split('.')[0] in PACKAGES


def _base_package(module, path, level):
    """The package a relative import of ``level`` dots in ``module`` starts from."""
    parts = module.split('.')
    if os.path.basename(path) != '__init__.py':
        parts = parts[:-1]              # a plain module: its package
    return parts[:len(parts) - (level - 1)] if level > 1 else parts


def imports_of(module, path, known):
    """[(line, imported module)] of every import of a layered package's module in ``module``.
    ``from a.b import c`` imports a.b.c where that is a module of ``known``, else a.b."""
    tree = ast.parse(open(path, 'rb').read(), path)
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.extend((node.lineno, a.name) for a in node.names if _in_packages(a.name))
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = '.'.join(_base_package(module, path, node.level) + ([node.module] if node.module else []))
            else:
                base = node.module
            if not _in_packages(base):
                continue
            for a in node.names:
                sub = base + '.' + a.name
                out.append((node.lineno, sub if sub in known else base))
    return sorted(out)


def _leading_literal(arg):
    """The literal text an argument starts with ('task_allocation.' of 'task_allocation.' + x)."""
    while isinstance(arg, ast.BinOp) and isinstance(arg.op, ast.Add):
        arg = arg.left
    if isinstance(arg, ast.JoinedStr) and arg.values:
        arg = arg.values[0]
    return arg.value if isinstance(arg, ast.Constant) and isinstance(arg.value, str) else None


def dynamic_imports(path):
    """[(line, literal)] of every __import__/import_module call whose module name starts with a
    literal naming a layered package (or a relative name)."""
    out = []
    for node in ast.walk(ast.parse(open(path, 'rb').read(), path)):
        if not isinstance(node, ast.Call) or not node.args:
            continue
        func = node.func
        name = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else None
        text = _leading_literal(node.args[0]) if name in DYNAMIC_CALLS else None
        if text is not None and (text.startswith('.') or _in_packages(text)):
            out.append((node.lineno, text))
    return out


def upward_imports(modules):
    """One line per import of a module of a higher layer than the importer's, and per module
    in no layer: 'importer (layer a) imports imported (layer b), line n'."""
    problems = []
    for module, path in sorted(modules.items()):
        own = layer_of(module)
        if own is None:
            problems.append('%s is in no layer of swarm_runtime.LAYERS' % module)
            continue
        for line, imported in imports_of(module, path, modules):
            theirs = layer_of(imported)
            if theirs is None or theirs > own:
                problems.append('%s (layer %s) imports %s (layer %s), line %d'
                                % (module, own, imported, theirs, line))
    return problems


def hidden_imports(modules):
    """One line per literal dynamic import outside swarm_runtime.node_table."""
    return ['%s imports %r by name, line %d (write an import statement)' % (module, text, line)
            for module, path in sorted(modules.items()) if module != DYNAMIC_IMPORTER
            for line, text in dynamic_imports(path)]


def repo_modules():
    modules = package_modules(os.path.join(REPO, 'src'))
    modules.update(package_modules(REPO))        # analysis/, a package at the top of the checkout
    return modules


MODULES = repo_modules()


def test_the_scan_finds_every_package_and_the_layer_maps_prefixes_that_exist():
    assert set(PACKAGES) == {'swarm_runtime', 'pagerank_trust', 'swarm_main', 'task_allocation', 'analysis'}
    assert set(PACKAGES) <= set(MODULES)
    assert 'swarm_main.channel.model' in MODULES and 'analysis.cli' in MODULES
    stale = [p for _, prefixes in LAYERS for p in prefixes if p not in MODULES]
    assert not stale, 'LAYERS names modules that do not exist: %s' % ', '.join(stale)


def test_a_module_is_in_the_layer_of_its_longest_prefix():
    assert layer_of('swarm_runtime.contract') == 0 and layer_of('swarm_runtime.convert') == 0
    assert layer_of('swarm_runtime.node_table') == 4 and layer_of('swarm_runtime.batch.runner') == 4
    assert layer_of('swarm_runtime') == 4 and layer_of('swarm_runtime.contracts') == 4   # no partial names
    assert layer_of('pagerank_trust.nodes.trust') == 1 and layer_of('swarm_main.world.faults') == 2
    assert layer_of('task_allocation.bounds') == 3 and layer_of('analysis.report') == 4
    assert layer_of('rospy') is None


def test_no_module_imports_a_layer_above_its_own():
    problems = upward_imports(MODULES)
    assert not problems, 'upward imports:\n' + '\n'.join(problems)


def test_no_module_imports_a_package_module_by_name_but_the_node_table():
    problems = hidden_imports(MODULES)
    assert not problems, '\n'.join(problems)


def test_every_import_of_a_package_module_names_one_that_exists():
    missing = ['%s imports %s, line %d' % (module, imported, line)
               for module, path in sorted(MODULES.items())
               for line, imported in imports_of(module, path, MODULES) if imported not in MODULES]
    assert not missing, 'imports of modules that do not exist:\n' + '\n'.join(missing)


# -- the checks themselves, on a made-up tree ---------------------------------------------------

def write(root, module, text, init=False):
    path = os.path.join(root, *module.split('.')) + ('/__init__.py' if init else '.py')
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w') as f:
        f.write(text)


def test_every_kind_of_upward_import_is_found(tmp_path):
    root = str(tmp_path)
    for package in ('swarm_runtime', 'pagerank_trust', 'swarm_main', 'task_allocation', 'swarm_main.channel'):
        write(root, package, '', init=True)
    write(root, 'swarm_runtime.checks', 'import math\nimport swarm_runtime.params\n')      # same layer: fine
    write(root, 'swarm_runtime.params', '')
    write(root, 'swarm_runtime.node_table', 'import importlib\nimportlib.import_module("task_allocation.x")\n')
    write(root, 'task_allocation.mission', 'from swarm_main.channel import model\n')      # downward: fine
    write(root, 'swarm_main.channel.model', 'from . import codec\nfrom ..view import draw\n')
    write(root, 'swarm_main.channel.codec', '')
    write(root, 'swarm_main.view', 'def draw():\n    import task_allocation.mission\n')
    write(root, 'pagerank_trust.trust', 'from task_allocation import mission as m\n'
                                        'from swarm_runtime import node_table\n'
                                        'x = __import__("swarm_main.view")\n'
                                        'import importlib\ny = importlib.import_module("task_allocation." + "mission")\n')
    modules = package_modules(root)
    assert upward_imports(modules) == [
        'pagerank_trust.trust (layer 1) imports task_allocation.mission (layer 3), line 1',
        'pagerank_trust.trust (layer 1) imports swarm_runtime.node_table (layer 4), line 2',
        'swarm_main.view (layer 2) imports task_allocation.mission (layer 3), line 2',
    ]
    model = 'swarm_main.channel.model'       # relative imports resolve to modules, or to their package
    assert imports_of(model, modules[model], modules) == [(1, 'swarm_main.channel.codec'), (2, 'swarm_main.view')]
    assert hidden_imports(modules) == [
        "pagerank_trust.trust imports 'swarm_main.view' by name, line 3 (write an import statement)",
        "pagerank_trust.trust imports 'task_allocation.' by name, line 5 (write an import statement)",
    ]
