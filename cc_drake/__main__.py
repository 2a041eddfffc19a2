import sys

from cc_drake.cli import main

sys.exit(main())
