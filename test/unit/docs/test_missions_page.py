"""docs/missions.md against task_allocation.mission: the page's key tables list exactly the keys
load_mission accepts, its example block is config/missions/example.yaml, the example's effective
values are those the page states, and every row of its error table gives the message shown."""
import os
import re

import pytest

from task_allocation import mission
from task_allocation.mission import MissionError, load_mission
from unit import REPO

PAGE = open(os.path.join(REPO, 'docs', 'missions.md')).read()
EXAMPLE = os.path.join(REPO, 'config', 'missions', 'example.yaml')


def table_after(heading_text):
    """The first column (backquotes stripped) of the table after the line holding ``heading_text``."""
    lines = PAGE[PAGE.index(heading_text):].splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith('|'))
    rows = []
    for line in lines[start + 2:]:
        if not line.startswith('|'):
            break
        rows.append(line)
    return rows


def first_cells(heading_text):
    return sorted(row.split('|')[1].strip().strip('`') for row in table_after(heading_text))


def test_the_key_tables_list_every_key():
    assert first_cells('Top level (a mapping') == sorted(mission._MISSION_KEYS)
    assert first_cells('A task entry (a mapping') == sorted(mission._TASK_KEYS)


def test_the_example_block_is_the_file():
    block = re.search(r'<!-- the mission file: config/missions/example.yaml -->\n```yaml\n(.*?)```', PAGE, re.S)
    assert block.group(1) == open(EXAMPLE).read()


def test_the_example_loads_with_the_values_the_page_states():
    tree = load_mission(EXAMPLE)
    assert tree.name == 'example' and len(tree.simple_tasks()) == 7
    values = {t: tree.effective_value(t) for t in tree.simple_tasks()}
    assert values == {10: 2.0, 11: 2.0, 12: 2.0, 13: 2.0, 20: 1.5, 21: 1.0, 22: 1.0}
    metas = [t for t in tree.tasks.values() if t.metatask and t.id != tree.root]
    assert sorted(t.weight for t in metas) == [1.0, 2.0]
    assert max(sum(v * v for v in tree.tasks[t].position[:2]) ** 0.5 for t in tree.simple_tasks()) <= 16.0


def error_rows():
    rows = table_after('<!-- errors: file content | message -->')
    out = []
    for row in rows:
        cells = [c.strip() for c in row.strip('|').split(' | ')]
        assert len(cells) == 3, row
        check, content, message = cells
        out.append((check, None if content == '(no file)' else content.strip('`'), message.strip('`')))
    return out


def test_the_error_table_covers_every_check():
    assert len(error_rows()) >= 28


@pytest.mark.parametrize('check, content, message', error_rows(), ids=[r[0] for r in error_rows()])
def test_each_error_row_gives_its_message(tmp_path, monkeypatch, check, content, message):
    monkeypatch.chdir(tmp_path)
    if content is not None:
        (tmp_path / 'bad.yaml').write_text(content + '\n')
    with pytest.raises(MissionError) as err:
        load_mission('bad.yaml')
    assert str(err.value) == message
