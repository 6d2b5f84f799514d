import sys

from swarm_main.batch.cli import main

sys.exit(main())
