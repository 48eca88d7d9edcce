"""A sphinx-gallery image scraper for the matplotlib ``Figure`` objects the library returns.

slingstab draws with matplotlib's object API (``matplotlib.figure.Figure``, no pyplot), so the
figures are not in pyplot's registry, where sphinx-gallery's own matplotlib scraper looks.  This
scraper saves every ``Figure`` bound to a name of the example (or in a list/tuple/dict bound to
one) after each code block, once.
"""
from matplotlib.figure import Figure
from sphinx_gallery.scrapers import figure_rst

DPI = 100  # small PNGs: the gallery pages stay light
_seen: dict[str, set[int]] = {}  # per example script: the ids of the figures already saved


def _figures(values):
    for value in values:
        if isinstance(value, Figure):
            yield value
        elif isinstance(value, (list, tuple)):
            yield from _figures(value)
        elif isinstance(value, dict):
            yield from _figures(value.values())


def scrape(block, block_vars, gallery_conf, **kwargs):
    """Save the example's new figures as the PNGs sphinx-gallery names; return their reST."""
    namespace = block_vars["example_globals"]
    seen = _seen.setdefault(block_vars["src_file"], set())
    paths = []
    for fig in _figures(list(namespace.values())):
        if id(fig) in seen:
            continue
        seen.add(id(fig))
        path = next(block_vars["image_path_iterator"])
        fig.savefig(path, dpi=DPI)
        paths.append(path)
    return figure_rst(paths, gallery_conf["src_dir"])
