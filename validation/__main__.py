import sys

from validation import interrupt

interrupt.install()
try:
    from validation.cli import main

    code = main()
except (KeyboardInterrupt, interrupt.Interrupted) as exc:
    why = interrupt.as_interrupted(exc)
    code = interrupt.report(why, getattr(why, "left", None))
sys.exit(code)
