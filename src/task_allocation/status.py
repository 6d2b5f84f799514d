"""TaskStatus vocabulary (thesis B.2.1 taskstatus): decisions, completions and releases.

One record says something about one task. Fields are those of TaskStatus.msg:

* ``status``: ``"assigned"`` (a decision: task -> ``owner``), ``"completed"`` (``owner`` completed
  it) or ``"released"`` (``owner`` gave it back to the market, B.2.6 re-auction).
* ``sender``: the agent the record *originates* from: the decider of a decision, the completing
  robot of a completion, the releasing owner of a release. Relays keep it unchanged (as Bid's
  sender stays the bidder), so a decision keeps naming its decider however many hops it took.
* ``stamp``: when the originator made it (seconds); relays keep it too.
* ``authority``: the decider's PageRank when it decided (decisions; 0 otherwise). It is checked
  as authority.check_suggestion does (finite, >= 0), not against 1: PageRank sums to 1 in
  theory, but the distributed estimate of a real run can leave [0, 1] (see the report), and the
  override rule only compares values.
* ``bid``: the winning bid the decision was made on (decisions; 0 otherwise).

``check_status`` validates a received record (untrusted input) with fixed reason strings, the
convention of ``pagerank_trust.validation``. ``apply_to_tasking`` turns a record that the
authority check has accepted into the market state of a ``tasking.Tasking``.
"""
from dataclasses import dataclass

from swarm_runtime import checks

ASSIGNED = 'assigned'
COMPLETED = 'completed'
RELEASED = 'released'
STATUSES = (ASSIGNED, COMPLETED, RELEASED)

BAD_STATUS = 'unknown status'
BAD_TASK = checks.BAD_TASK
BAD_SENDER = 'unknown sender'
BAD_OWNER = 'unknown owner'
BAD_AUTHORITY = checks.BAD_AUTHORITY
BAD_BID = checks.BAD_BID
BAD_STAMP = checks.BAD_STAMP
RELEASE_NOT_BY_OWNER = 'release not sent by its owner'


@dataclass(frozen=True)
class StatusRecord:
    """The content of one TaskStatus message."""
    task: int
    status: str
    sender: str
    owner: str
    authority: float
    bid: float
    stamp: float


def check_status(record, known_agents, orphan_release=False):
    """(ok, reason) for a received StatusRecord; reason is '' when ok.

    ``known_agents``: the agent names of the scenario; sender and owner must be among them.
    ``orphan_release`` (recovery): a release may come from another agent than the owner
    (the release of a lost owner's task, arbitration.Arbiter).
    """
    if record.status not in STATUSES:
        return False, BAD_STATUS
    if not checks.is_task_id(record.task):
        return False, BAD_TASK
    if record.sender not in known_agents:
        return False, BAD_SENDER
    if record.owner not in known_agents:
        return False, BAD_OWNER
    if not checks.is_finite(record.authority) or record.authority < 0.0:
        return False, BAD_AUTHORITY
    if not checks.is_finite(record.bid):
        return False, BAD_BID
    if not checks.is_stamp(record.stamp):
        return False, BAD_STAMP
    if record.status == RELEASED and record.sender != record.owner and not orphan_release:
        return False, RELEASE_NOT_BY_OWNER
    return True, ''


def apply_to_tasking(tasking, record):
    """Update a Tasking's market with an accepted record (from the local authority check)."""
    if record.status == ASSIGNED:
        tasking.mark_assigned(record.task, record.owner)
    elif record.status == COMPLETED:
        tasking.mark_completed(record.task)
    elif record.status == RELEASED:
        tasking.release(record.task)
