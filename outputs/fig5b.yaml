version: 1
charts:
- name: fig5b
  kind: stability-region
  subsystem: lateral
  title: Fig. 5b  Lateral stability, D/W = 1.0
  grid:
    mass_ratio:
      start: 0.02
      stop: 3
      num: 161
    length:
      start: 0.1
      stop: 20
      num: 161
    drag_weight: 1.0
  x: length
  y: mass_ratio
  overlay_analytic: true
  formats:
  - png
