"""The explorer's page: a Bokeh document on a :class:`slingstab.explore.View`.

One :class:`Explorer` per browser session.  Widgets edit the view; every edit
asks for a redraw through :class:`Latest`, which keeps only the newest request
(dragging a slider queues no backlog: the redraw that runs reads the state the
widgets hold when it starts).  Errors in what the user typed or put in the URL
are shown on the page and leave the server serving.
"""
from __future__ import annotations

import base64
import math

import numpy as np
from bokeh.events import MouseMove, Tap
from bokeh.layouts import column, row
from bokeh.models import (Button, ColumnDataSource, CustomJS, CustomJSHover, Div, HoverTool, Legend, LegendItem,
                          LinearColorMapper, PreText, Range1d, Select, Slider, TextInput)
from bokeh.plotting import figure

from . import explore
from .charts import (ANALYTIC_COLOR, DYNAMIC_COLOR, REGION_COLORS, REGION_NAMES, SPLIT_COLOR, STATIC_COLOR)
from .domain import SYMBOLS
from .errors import InputError

LINE_STYLE = {"static": (STATIC_COLOR, 2, "static boundary"), "dynamic": (DYNAMIC_COLOR, 2, "dynamic boundary"),
              "split": (SPLIT_COLOR, 1, "divergence / oscillation divide")}
#: Map frame [px]: one pixel per point of the default 400 × 400 grid.
FRAME = 400
DOWNLOAD_JS = """
const blob = new Blob([data], {type: mime});
const a = document.createElement('a');
a.href = URL.createObjectURL(blob); a.download = name; document.body.appendChild(a); a.click(); a.remove();
"""


class Latest:
    """Run ``job`` on the next tick, once, however many requests arrive before it starts."""

    def __init__(self, schedule, job):
        self._schedule, self._job, self._pending = schedule, job, False

    def request(self):
        """Ask for a run; no-op when one is already waiting (it will see the newest state)."""
        if not self._pending:
            self._pending = True
            self._schedule(self._run)

    def _run(self):
        self._pending = False
        self._job()


def _parameter_label(name):
    return f"{SYMBOLS[name]} ({name})"


class Explorer:
    """The page of one session.

    Parameters
    ----------
    doc : bokeh.document.Document
    query : dict[str, str]
        The URL's query arguments (a bad one is reported on the page; the default view is shown).
    schedule : callable, optional
        Runs a callback later (default ``doc.add_next_tick_callback``); the benchmark passes one that
        runs it at once.
    """

    def __init__(self, doc, query, schedule=None):
        self.doc = doc
        schedule = schedule or doc.add_next_tick_callback
        self.message = Div(text="", styles={"color": "#b30000", "font-weight": "bold"}, name="message")
        try:
            self.view = explore.parse_query(query)
        except InputError as exc:
            self.view = explore.parse_query({})
            self.message.text = f"error in the link: {exc}; showing the default view"
        self.redraw_later = Latest(schedule, self.redraw)
        self.curve_later = Latest(schedule, self.draw_curve)
        self.point_later = Latest(schedule, self.describe_point)
        self._hover = None
        self._clicked = None
        self._exact = {}
        self._shown = None  # (mode, x, y, scales, ranges) of the figure on the page
        self.source = ColumnDataSource(data=dict(image=[], x=[], y=[], dw=[], dh=[]), name="map_source")
        self.lines = {k: ColumnDataSource(data=dict(xs=[], ys=[])) for k in LINE_STYLE}
        self.curve = ColumnDataSource(data=dict(x=[], y=[]), name="curve_source")
        self.history = ColumnDataSource(data=dict(t=[], theta=[], lam=[]), name="history_source")
        self._widgets()
        self.plot = self._map_figure()
        self.layout = row(self.controls, column(self.message, self.plot_holder, self.readout, self.share),
                          column(self.modes, self.simulate, self.history_plot, self.yaml), name="layout")
        self.plot_holder.children = [self.plot]
        doc.add_root(self.layout)
        doc.title = "slingstab explore"
        self.redraw()

    # ------------------------------------------------------------------ widgets
    def _widgets(self):
        v = self.view
        names = list(explore.PARAMETERS)
        opts = [(p, _parameter_label(p)) for p in names]
        dim = v.vehicle is not None
        self.mode = Select(title="mode", value="dimensional" if dim else "nondimensional",
                           options=["nondimensional", "dimensional"], name="mode")
        self.x = Select(title="x axis", value=v.x.name if not dim else "length", options=opts, name="x")
        self.y = Select(title="y axis", value=v.y.name if not dim else "mass_ratio", options=opts, name="y")
        nd = explore.parse_query({}) if dim else v
        self.x_range = TextInput(title="x range START:STOP[:NUM][:log]", value=nd.x.text(), name="x_range")
        self.y_range = TextInput(title="y range START:STOP[:NUM][:log]", value=nd.y.text(), name="y_range")
        self.x_scale = Select(title="x scale", value=nd.x.spacing, options=["linear", "log"], name="x_scale")
        self.y_scale = Select(title="y scale", value=nd.y.spacing, options=["linear", "log"], name="y_scale")
        for axis, scale, rng in ((self.x, self.x_scale, self.x_range), (self.y, self.y_scale, self.y_range)):
            axis.on_change("value", lambda attr, old, new, rng=rng: setattr(rng, "value", explore.default_range(new)))
            scale.on_change("value", lambda attr, old, new, rng=rng: setattr(rng, "value", _with_scale(rng.value, new)))
            rng.on_change("value", lambda attr, old, new, scale=scale: setattr(
                scale, "value", "log" if new.strip().endswith(":log") else "linear"))
        self.subsystem = Select(title="subsystem", value=v.subsystem, options=list(explore.SUBSYSTEMS),
                                name="subsystem")
        self.sliders = {p: self._slider(p, nd.fixed.get(p, explore.SLIDER_DEFAULTS[p])) for p in names}
        veh = v.vehicle or explore.Vehicle({"preset": "ch54"})
        self.vehicle_inputs = {k: TextInput(title=k.replace("_", " ") + ("" if k == "preset" else " (with units)"),
                                            value=str(veh.spec.get(k, "")), name=k) for k in explore.VEHICLE_KEYS}
        self.speed = TextInput(title="airspeed START:STOP [kt]", value=f"{veh.speed[0]:g}:{veh.speed[1]:g}",
                               name="speed")
        self.tether = TextInput(title="tether length START:STOP", value=f"{veh.tether[0]:g}:{veh.tether[1]:g}",
                                name="tether_length")
        self.tether_unit = Select(title="tether unit", value=veh.length_unit, options=["ft", "m"], name="tether_unit")
        for w in (self.mode, self.x, self.y, self.x_range, self.y_range, self.subsystem, self.speed, self.tether,
                  self.tether_unit, *self.vehicle_inputs.values()):
            w.on_change("value", lambda attr, old, new: self.redraw_later.request())
        self.yaml_button = Button(label="Export YAML config", name="export_yaml")
        self.png_button = Button(label="Export PNG (as slingstab chart)", name="export_png")
        self.png_button.on_click(self.export_png)
        # a link, not a scripted download: a browser lets a page start one download by itself, not two
        self.png_link = Div(text="", name="png_link")
        self.nondim_box = column(row(self.x, self.x_scale), self.x_range, row(self.y, self.y_scale), self.y_range,
                                 *self.sliders.values())
        self.dim_box = column(*self.vehicle_inputs.values(), self.speed, self.tether, self.tether_unit)
        self.controls = column(Div(text="<b>slingstab explore</b>"), self.mode, self.subsystem, self.nondim_box,
                               self.dim_box, self.yaml_button, self.png_button, self.png_link,
                               width=300)
        self.plot_holder = column()
        self.readout = Div(text="move the mouse over the map", name="readout", width=FRAME + 200)
        self.share = Div(text="", name="share")
        self.share.js_on_change("text", CustomJS(code="const a = this.text.match(/href=\"([^\"]*)\"/); "
                                                       "if (a) window.history.replaceState(null, '', a[1]);"))
        self.modes = PreText(text="click the map for the modes there", name="modes", width=900)
        self.simulate = Button(label="Simulate the nonlinear model here", name="simulate", disabled=True)
        self.simulate.on_click(self.run_simulation)
        self.history_plot = figure(width=720, height=260, x_axis_label="t [v/g]", y_axis_label="deviation [deg]",
                                   title="nonlinear time history (slingstab simulate's default perturbation)",
                                   name="history", x_range=Range1d(0, 1), y_range=Range1d(-1, 1))
        self.history_plot.line("t", "theta", source=self.history, legend_label="tether angle θ − θe",
                               color=DYNAMIC_COLOR)
        self.history_plot.line("t", "lam", source=self.history, legend_label="lateral angle λ", color=ANALYTIC_COLOR)
        self.yaml = PreText(text="", name="yaml", width=720)
        self.yaml_button.js_on_click(CustomJS(args=dict(pre=self.yaml), code="const data = pre.text, "
                                              "mime = 'text/yaml', name = 'explore.yaml';" + DOWNLOAD_JS))

    def _slider(self, name, value):
        lo, hi, scale = explore.SLIDERS[name]
        if scale == "log":
            pos = math.log10(min(max(value, lo), hi)) if value > 0 else math.log10(lo)
            s = Slider(start=math.log10(lo), end=math.log10(hi), value=pos, step=0.01, show_value=False,
                       title=f"{_parameter_label(name)} = {value:.4g}", name=name)
        else:
            s = Slider(start=lo, end=hi, value=min(max(value, lo), hi), step=0.01, title=_parameter_label(name),
                       name=name)
        s.on_change("value", lambda attr, old, new: self.redraw_later.request())
        self._exact[name] = (s.value, float(value))
        return s

    def slider_value(self, name) -> float:
        """The parameter value a slider stands for [-]: the link's exact value until it is moved, then its
        position (10^position on a log slider)."""
        s = self.sliders[name]
        pos, exact = self._exact[name]
        if s.value == pos:
            return exact
        value = 10.0 ** s.value if explore.SLIDERS[name][2] == "log" else float(s.value)
        if explore.SLIDERS[name][2] == "log":
            s.title = f"{_parameter_label(name)} = {value:.4g}"
        return value

    # ------------------------------------------------------------------ view
    def read_view(self) -> explore.View:
        """The view the widgets describe (InputError for what cannot be read)."""
        if self.mode.value == "dimensional":
            q = {k: w.value.strip() for k, w in self.vehicle_inputs.items() if w.value.strip()}
            q.update(mode="dimensional", speed=self.speed.value.strip(), tether_length=self.tether.value.strip(),
                     tether_unit=self.tether_unit.value, subsystem=self.subsystem.value)
            return explore.parse_query(q)
        x, y = self.x.value, self.y.value
        if x == y:
            raise InputError(f"x and y are both {x!r}; choose two different parameters")
        fixed = {p: self.slider_value(p) for p in explore.PARAMETERS if p not in (x, y)}
        for p, value in fixed.items():
            explore.check_value(p, value)
        return explore.View(explore.parse_axis(x, self.x_range.value.strip()),
                            explore.parse_axis(y, self.y_range.value.strip()), fixed, self.subsystem.value)

    def redraw(self):
        """Read the widgets, recompute the map and show it (the slider path: ≤ 100 ms at 400 × 400)."""
        try:
            view = self.read_view()
            data = explore.region_map(view)
        except (InputError, ValueError) as exc:  # what was typed cannot be drawn: say so, keep the last view
            self.message.text = f"error: {exc}"
            return
        if self._shown is not None:  # the first drawing keeps the link's error in view; later ones clear it
            self.message.text = ""
        self.view = view
        self._show(view, data)
        self.share.text = f'<a href="?{explore.to_query(view)}" id="share-link">link to this view</a>'
        self.yaml.text = explore.to_config(view)
        self.png_link.text = ""  # a PNG of the previous view is gone with it
        self.curve.data = dict(x=[], y=[])
        self.curve_later.request()

    def _show(self, view, data):
        dim = view.vehicle is not None
        self.nondim_box.visible, self.dim_box.visible = not dim, dim
        for name, slider in self.sliders.items():
            slider.visible = name in view.fixed
        key = (dim, view.x.name, view.y.name, view.x.spacing, view.y.spacing, view.x.start, view.x.stop,
               view.y.start, view.y.stop)
        if key != self._shown:
            self.plot = self._map_figure()
            self.plot_holder.children = [self.plot]
            self._shown = key
        (x0, dw), (y0, dh) = _extent(data.x, view.x.spacing), _extent(data.y, view.y.spacing)
        self.source.data = dict(image=[data.codes], x=[x0], y=[y0], dw=[dw], dh=[dh])
        for kind, src in self.lines.items():
            xs, ys = data.lines.get(kind, ([], []))
            src.data = dict(xs=xs, ys=ys)

    def _map_figure(self):
        v = self.view
        dim = v.vehicle is not None
        xlabel = "airspeed [kt]" if dim else _parameter_label(v.x.name)
        ylabel = f"tether length [{v.vehicle.length_unit}]" if dim else _parameter_label(v.y.name)
        (x0, dw), (y0, dh) = (_extent(v.x.values(), v.x.spacing), _extent(v.y.values(), v.y.spacing)) if not dim \
            else ((v.x.start, v.x.stop - v.x.start), (v.y.start, v.y.stop - v.y.start))
        p = figure(frame_width=FRAME, frame_height=FRAME, x_axis_label=xlabel, y_axis_label=ylabel,
                   x_axis_type=v.x.spacing if not dim else "linear", y_axis_type=v.y.spacing if not dim else "linear",
                   x_range=Range1d(x0, x0 + dw), y_range=Range1d(y0, y0 + dh), tools="pan,wheel_zoom,reset,tap",
                   title=f"{v.subsystem} stability", name="map", toolbar_location="above")
        mapper = LinearColorMapper(palette=list(REGION_COLORS), low=-0.5, high=len(REGION_COLORS) - 0.5)
        img = p.image(image="image", x="x", y="y", dw="dw", dh="dh", source=self.source, color_mapper=mapper)
        names = CustomJSHover(code=f"return {list(REGION_NAMES)!r}[value] || '';")
        p.add_tools(HoverTool(renderers=[img], tooltips=[(xlabel, "$x{0.000g}"), (ylabel, "$y{0.000g}"),
                                                         ("verdict", "@image{custom}")],
                              formatters={"@image": names}))
        # a legend draws a glyph only when its renderer has data: one zero-area quad in the corner each
        items = [LegendItem(label=name, renderers=[p.quad(left=[x0], right=[x0], top=[y0], bottom=[y0],
                                                          fill_color=color, line_color="#666666")])
                 for name, color in zip(REGION_NAMES[:4], REGION_COLORS[:4])]
        for kind, (color, width, label) in LINE_STYLE.items():
            items.append(LegendItem(label=label, renderers=[p.multi_line("xs", "ys", source=self.lines[kind],
                                                                         color=color, line_width=width)]))
        items.append(LegendItem(label="critical length ℓ̂c", renderers=[p.line(
            "x", "y", source=self.curve, color=ANALYTIC_COLOR, line_width=2, line_dash="dashed")]))
        p.add_layout(Legend(items=items, location="top_left"), "right")
        p.on_event(MouseMove, self._mouse)
        p.on_event(Tap, self._tap)
        return p

    # ------------------------------------------------------------------ the deferred parts
    def draw_curve(self):
        """The critical-length curve along an ℓ̂ axis (root-finding: after the map, never delaying it)."""
        view = self.view
        try:
            found = explore.critical_curve(view)
        except InputError as exc:
            self.message.text = f"error: {exc}"
            return
        if found is not None:
            other, lc = found
            ok = np.isfinite(lc) & (lc > 0)  # 0: unstable at every length, no curve to draw
            xs, ys = (lc[ok], other[ok]) if view.x.name == "length" else (other[ok], lc[ok])
            self.curve.data = dict(x=xs.tolist(), y=ys.tolist())

    def _mouse(self, event):
        self._hover = (event.x, event.y)
        self.point_later.request()

    def describe_point(self):
        """The readout under the mouse: parameters, verdict, dominant eigenvalue."""
        if self._hover is None or self._hover[0] is None:
            return
        try:
            params = explore.point_parameters(self.view, *self._hover)
            verdict, _ = explore.point_report(params)
            lam = explore.dominant_eigenvalue(self.view, params)
        except (InputError, ValueError) as exc:
            self.readout.text = f"outside the model here ({exc})"
            return
        text = ", ".join(f"{SYMBOLS[k]} = {v:.4g}" for k, v in zip(explore.PARAMETERS, params))
        self.readout.text = (f"{text}: <b>{verdict}</b>; dominant eigenvalue λ = {lam.real:+.4g} "
                             f"{'+' if lam.imag >= 0 else '−'} {abs(lam.imag):.4g}i [g/v]")

    def _tap(self, event):
        try:
            params = explore.point_parameters(self.view, event.x, event.y)
            verdict, tables = explore.point_report(params)
        except (InputError, ValueError) as exc:
            self.message.text = f"error: {exc}"
            return
        self._clicked = params
        head = "   ".join(f"{SYMBOLS[k]} = {v:.6g}" for k, v in zip(explore.PARAMETERS, params))
        self.modes.text = f"{head}\n\n{tables}\n\nvehicle: {verdict}"
        self.simulate.disabled = False

    def run_simulation(self):
        """The nonlinear time history at the clicked point (slingstab simulate's defaults)."""
        from . import simulation

        if self._clicked is None:
            return
        p = self._clicked
        try:
            res = simulation.simulate_response(*p)
        except InputError as exc:
            self.message.text = f"error: {exc}"
            return
        deg = 180.0 / math.pi
        theta, lam = (res.states[3] - res.trim[3]) * deg, (res.states[4] - res.trim[4]) * deg
        self.history.data = dict(t=res.time.tolist(), theta=theta.tolist(), lam=lam.tolist())
        top = float(max(np.abs(theta).max(), np.abs(lam).max(), 1e-9))
        self.history_plot.x_range.update(start=0.0, end=float(res.time[-1]))
        self.history_plot.y_range.update(start=-1.05 * top, end=1.05 * top)
        start = ", ".join(f"{k} = {v:.3g}" for k, v in res.perturbation.items())
        self.history_plot.title.text = (f"nonlinear run from {start}: measured rate {res.measured_rate:+.4g}, "
                                        f"linear {res.predicted_eigenvalue.real:+.4g} [g/v] ({res.dominant})")

    def export_png(self):
        """Offer the PNG ``slingstab chart`` draws from the exported config, as a download link."""
        b64 = base64.b64encode(explore.render_png(self.view)).decode("ascii")
        self.png_link.text = (f'<a href="data:image/png;base64,{b64}" download="explore.png">save explore.png</a> '
                              f"(the chart of this view)")


def _with_scale(text, scale):
    """A range text with ``:log`` added or removed."""
    base = text.strip().removesuffix(":log")
    return base + (":log" if scale == "log" else "")


def _extent(values, spacing):
    """(start, width) of an image whose pixel centres are ``values`` (uniform, or geometric on a log axis)."""
    v = np.asarray(values, dtype=float)
    if spacing == "log":
        half = math.sqrt(v[1] / v[0])
        return float(v[0] / half), float(v[-1] * half - v[0] / half)
    half = 0.5 * (v[1] - v[0])
    return float(v[0] - half), float(v[-1] - v[0] + 2 * half)


def make_document(doc):
    """Bokeh application handler: one :class:`Explorer` per session, from the page's query."""
    args = doc.session_context.request.arguments if doc.session_context else {}
    query = {k: (v[-1].decode("utf-8", "replace") if isinstance(v[-1], bytes) else str(v[-1]))
             for k, v in args.items() if v}
    Explorer(doc, query)
