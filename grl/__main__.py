from grl.cli import main

raise SystemExit(main())
