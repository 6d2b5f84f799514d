"""The README and docs/: every relative link resolves, no user-facing text cites an issue number,
and none names a module path that the restructuring moved."""
import os
import re

import pytest

from unit import REPO

PAGES = ['README.md', 'CHANGELOG.md', 'analysis/README.md'] + sorted(
    os.path.join('docs', f) for f in os.listdir(os.path.join(REPO, 'docs')) if f.endswith('.md'))
LINK = re.compile(r'(?<!!)\[[^\]]*\]\(([^)\s]+)\)|!\[[^\]]*\]\(([^)\s]+)\)')
# User-facing text outside the code: config comments, launch docs, messages, make help.
TEXT_DIRS = ('config', 'launch', 'msg', 'srv')
ISSUE = re.compile(r'\b[Ii]ssues? ?#?\d+')
# Old module paths (the CHANGELOG's table of moves names them on purpose).
OLD_MODULES = re.compile(r'\bswarm_main[./](runtime|params|modes|scenario_args|agents|nodeutil|node_registry|'
                         r'diagnostics|ros_runtime|fake_runtime|agent_process|batch|codec|auth|wire|bounds|'
                         r'kinematics|simclock|faults|adversary)\b')


def links(text):
    for m in LINK.finditer(text):
        target = m.group(1) or m.group(2)
        if not re.match(r'^[a-z]+:', target) and not target.startswith('#'):
            yield target.split('#')[0]


def test_the_pages_exist_and_link_somewhere():
    assert 'docs/nodes.md' in PAGES and len(PAGES) >= 10
    assert sum(1 for _ in links(open(os.path.join(REPO, 'README.md')).read())) >= 10


@pytest.mark.parametrize('page', PAGES)
def test_every_relative_link_resolves(page):
    base = os.path.dirname(os.path.join(REPO, page))
    dead = [t for t in links(open(os.path.join(REPO, page)).read()) if not os.path.exists(os.path.join(base, t))]
    assert dead == [], '%s: dead links %s' % (page, dead)


def test_a_dead_link_is_found():
    assert list(links('see [x](no/such.md) and [web](https://x.org) and [a](#top)')) == ['no/such.md']


def user_text_files():
    for page in PAGES:
        yield page
    for top in TEXT_DIRS:
        for dirpath, _, files in os.walk(os.path.join(REPO, top)):
            for f in files:
                yield os.path.relpath(os.path.join(dirpath, f), REPO)
    yield 'Makefile'


def test_no_user_facing_text_cites_an_issue_number():
    hits = ['%s: %s' % (f, m.group(0)) for f in user_text_files()
            for m in ISSUE.finditer(open(os.path.join(REPO, f), errors='replace').read())]
    assert hits == []


def test_no_user_facing_text_names_a_moved_module():
    hits = ['%s: %s' % (f, m.group(0)) for f in user_text_files() if f != 'CHANGELOG.md'
            for m in OLD_MODULES.finditer(open(os.path.join(REPO, f), errors='replace').read())]
    assert hits == []


def test_the_readme_is_an_entry_point():
    lines = open(os.path.join(REPO, 'README.md')).read().splitlines()
    assert len(lines) <= 250
    commands = [i for i, line in enumerate(lines) if line.startswith(('make run', 'make test'))]
    assert commands and commands[0] < 20, 'the two commands come first'
