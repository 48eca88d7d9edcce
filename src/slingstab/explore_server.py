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
    """Serve until a signal (Ctrl-C, SIGTERM, SIGHUP); then stop the server and raise
    :class:`~slingstab.errors.Interrupted`, which the CLI reports in one line (exit 130 for Ctrl-C).

    The signals are taken by the event loop while it serves: raised inside a callback, the CLI's
    exception would be caught and logged by asyncio, and the server would go on.
    """
    import signal

    from . import errors

    server, url = start(host, port)
    loop = server.io_loop.asyncio_loop
    caught = []

    def stop(signum):
        """The loop's signal handler: stop serving (a second signal: leave at once)."""
        if caught:  # a second signal while stopping: leave now
            raise errors.Interrupted(signum)
        caught.append(signum)
        server.io_loop.stop()

    previous = {s: signal.getsignal(s) for s in errors.SIGNALS if signal.getsignal(s) is not signal.SIG_IGN}
    try:
        for s in previous:
            loop.add_signal_handler(s, stop, s)
        link = url + (f"?{query}" if query else "")
        print(link, flush=True)
        if open_browser:
            import webbrowser

            server.io_loop.add_callback(webbrowser.open, link)
        server.io_loop.start()
    finally:
        server.stop()
        for s, handler in previous.items():
            loop.remove_signal_handler(s)
            signal.signal(s, handler)
    if caught:
        raise errors.Interrupted(caught[0])
