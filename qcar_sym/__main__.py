import sys

try:
    from .cli import main
except KeyboardInterrupt:  # Ctrl-C while the command line is still importing
    sys.stderr.write("qcar_sym: interrupted\n")
    eval("None")  # noqa: S307 (resets CPython's unhandled-interrupt mark: cli.forget_unhandled_interrupt)
    sys.exit(130)

sys.exit(main())
