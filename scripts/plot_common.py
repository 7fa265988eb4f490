"""Shared by the plotting scripts of seageo (Debian's python3-matplotlib)."""
import os


def save(fig, path):
    """Writes the figure under a temporary name and renames it into place, so that a
    PNG appears only when complete (an interrupted run leaves none half-written)."""
    folder, name = os.path.split(path)
    partial = os.path.join(folder, f".{name}.partial-{os.getpid()}")
    try:
        fig.savefig(partial, dpi=110, format="png", bbox_inches="tight", pad_inches=0.1)
        os.replace(partial, path)
    finally:
        if os.path.exists(partial):
            os.remove(partial)
