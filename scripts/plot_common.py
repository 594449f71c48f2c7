"""What the plotting scripts share: matplotlib without a display (Debian's python3-matplotlib, Agg backend)
and the one way a figure is written, so that their PNGs have the same layout and resolution."""
import os


def pyplot():
    """matplotlib.pyplot on the Agg backend (no display needed); raises ImportError where it is missing."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, out, name):
    """Writes fig as out/name (tight layout, 110 dpi), closes it and returns the path."""
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    pyplot().close(fig)
    return path
