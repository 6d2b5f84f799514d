"""The worked examples of docs/extending.md (docs/examples/*.py), loaded as modules of their own
name so that a node table entry's 'module:Class' resolves them (docs/ is not on the path, and
nothing in test/ edits sys.path)."""
import importlib.util
import os
import sys

import yaml

from unit import REPO

EXAMPLES = os.path.join(REPO, 'docs', 'examples')


def load(name):
    """docs/examples/<name>.py as module ``name``."""
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, os.path.join(EXAMPLES, name + '.py'))
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


def config(name):
    """The parameters of docs/examples/<name>.yaml."""
    with open(os.path.join(EXAMPLES, name + '.yaml')) as f:
        return yaml.safe_load(f)


def config_path(name):
    return os.path.join(EXAMPLES, name + '.yaml')
