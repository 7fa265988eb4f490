"""Shared by the plotting scripts of seageo (Debian's python3-matplotlib)."""
import argparse
import os
import sys
import warnings


def arguments(description, positional, help_text):
    """The scripts' command line: one positional argument and --quiet, which also
    silences the warnings of matplotlib and numpy."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument(positional, help=help_text)
    parser.add_argument("--quiet", action="store_true", help="no message or warning on stderr")
    args = parser.parse_args()
    if args.quiet:
        warnings.simplefilter("ignore")
    return args


def save(fig, path, tight=False):
    """Writes the figure under a temporary name and renames it into place, so that a
    PNG appears only when complete (an interrupted run leaves none half-written).
    tight: crop to what is drawn, for a figure with a legend outside its axes (it costs
    one more drawing of the figure; tight_layout() does for the others)."""
    folder, name = os.path.split(path)
    partial = os.path.join(folder, f".{name}.partial-{os.getpid()}")
    try:
        extra = {"bbox_inches": "tight", "pad_inches": 0.1} if tight else {}
        fig.savefig(partial, dpi=110, format="png", **extra)
        os.replace(partial, path)
    except OSError as e:  # a full disk, a vanished directory: one line, not a traceback
        print(f"{os.path.basename(sys.argv[0])}: cannot write {path}: {e.strerror or e}", file=sys.stderr)
        sys.exit(1)
    finally:
        if os.path.exists(partial):
            os.remove(partial)


def run(main):
    """Runs a script's main: its exit code; an interrupt (Ctrl-C, seageo's process group
    stopped) ends it quietly, leaving no partial PNG (save() writes under another name)."""
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        sys.exit(130)
