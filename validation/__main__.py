import sys

try:
    from validation import interrupt
except KeyboardInterrupt:
    print("interrupted by SIGINT", file=sys.stderr, flush=True)
    sys.exit(130)

interrupt.install()
try:
    from validation.cli import main

    code = main()
except (KeyboardInterrupt, interrupt.Interrupted) as exc:
    why = interrupt.as_interrupted(exc)
    code = interrupt.report(why, getattr(why, "left", None))
sys.exit(code)
