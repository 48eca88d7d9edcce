# The paper's CH-54 example (620 slug helicopter, 46.6 slug conex box, D/W = 1.54 at 100 kt):
# critical tether length against airspeed, Eq. (18), holding the load's drag constant K_L fixed.
version: 1
charts:
  - name: ch54-speed
    kind: critical-length-speed
    title: "CH-54 with conex box: critical length vs airspeed (b = 1)"
    vehicle:
      preset: ch54
    speed: {start: 20kt, stop: 200kt, num: 181}
    overlay_analytic: true
    formats: [png]

  - name: ch54-speed-f50
    kind: critical-length-speed
    title: "CH-54 with conex box and helicopter drag area 50 ft²"
    vehicle:
      preset: ch54
      helicopter_drag_area: 50ft^2
    speed: {start: 20kt, stop: 200kt, num: 181}
    overlay_analytic: true
    formats: [png]

  # The operational question: which airspeeds and tether lengths are stable for this helicopter and load?
  - name: ch54-region
    kind: stability-region-speed
    subsystem: combined
    vehicle:
      preset: ch54
      helicopter_drag_area: 50ft^2
    speed: {start: 20kt, stop: 160kt, num: 71}
    tether: {start: 50ft, stop: 50000ft, num: 121, spacing: log}
    formats: [png]
