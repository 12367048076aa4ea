import sys

from showme.clients.cli.main import main

sys.exit(main())
