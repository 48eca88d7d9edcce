version: 1
charts:
- name: fig2a
  kind: stability-region
  subsystem: longitudinal
  title: Fig. 2a  Longitudinal stability, b = 1, D/W = 0.1
  grid:
    mass_ratio:
      start: 0.02
      stop: 3
      num: 161
    length:
      start: 1
      stop: 800
      num: 161
    drag_weight: 0.1
    ballistic_ratio: 1
  x: length
  y: mass_ratio
  overlay_analytic: true
  formats:
  - png
