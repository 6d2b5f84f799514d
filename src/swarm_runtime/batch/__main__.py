import sys

from swarm_runtime.batch.cli import main

sys.exit(main())
