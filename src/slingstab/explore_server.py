"""``slingstab explore``: the Bokeh server that serves :mod:`slingstab.explore_app`.

Bound to 127.0.0.1 unless another host is asked for; port 0 lets the system
choose a free one, and the page's websocket accepts only the address served.
The server runs until interrupted; whatever ends it, it is stopped and its
sockets closed before the command returns.
"""
from __future__ import annotations

LOOPBACK = "127.0.0.1"


def missing_extra() -> str | None:
    """Why ``explore`` cannot run (the ``[explore]`` extra is absent), or None."""
    try:
        import bokeh.server.server  # noqa: F401
    except ImportError:
        return "slingstab explore needs the explore extra: pip install 'slingstab[explore]'"
    return None


def start(host: str = LOOPBACK, port: int = 0):
    """Bind ``host:port`` (0: a free port) and start the server on the current IOLoop.

    Returns
    -------
    server : bokeh.server.server.BaseServer
    url : str
    """
    import logging

    from bokeh.application import Application
    from bokeh.application.handlers import FunctionHandler
    from bokeh.server.server import BaseServer
    from bokeh.server.tornado import BokehTornado
    from bokeh.server.util import bind_sockets
    from tornado.httpserver import HTTPServer
    from tornado.ioloop import IOLoop

    from .errors import InputError
    from .explore_app import make_document

    for name in ("bokeh", "tornado"):  # the command's own lines are the only output
        logging.getLogger(name).setLevel(logging.ERROR)
    try:
        sockets, port = bind_sockets(host, port)
    except OSError as exc:
        raise InputError(f"cannot serve on {host}:{port}: {exc.strerror or exc}") from None
    shown = "127.0.0.1" if host in ("", "0.0.0.0", "::") else host
    origins = [f"{shown}:{port}"] + ([f"localhost:{port}"] if host == LOOPBACK else [])
    app = BokehTornado({"/": Application(FunctionHandler(make_document))}, extra_websocket_origins=origins)
    http = HTTPServer(app)
    http.add_sockets(sockets)
    server = BaseServer(IOLoop.current(), app, http)
    server.start()
    return server, f"http://{shown}:{port}/"


def serve(host: str = LOOPBACK, port: int = 0, open_browser: bool = True, query: str = "") -> None:
    """Serve until interrupted (Ctrl-C: the signal's exception leaves here after the server stopped)."""
    server, url = start(host, port)
    try:
        print(url + (f"?{query}" if query else ""), flush=True)
        if open_browser:
            import webbrowser

            server.io_loop.add_callback(webbrowser.open, url + (f"?{query}" if query else ""))
        server.io_loop.start()
    finally:
        server.stop()
        server.io_loop.stop()
