from tgc.cli import main

raise SystemExit(main())
