"""swarm_main (layer 2): the thesis's state synchronisation (``state_sync``) and swarm-follow field
(``formation``), the acoustic channel and wire format (``channel/``), the simulated world
(``world/``), the live view's geometry (``view``), and their node classes (``nodes/``).
Plain Python except ``convert`` and ``nodes/``, which use the generated messages; the layer map is
in ``swarm_runtime``."""
