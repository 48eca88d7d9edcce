version: 1
charts:
- name: general-b-combined
  kind: stability-region
  subsystem: combined
  title: Combined (longitudinal and lateral) stability for b ≠ 1, D/W = 1
  grid:
    mass_ratio:
      start: 0.02
      stop: 3
      num: 121
    length:
      start: 0.1
      stop: 20
      num: 121
    drag_weight: 1.0
    ballistic_ratio:
    - 0.25
    - 1
    - 4
  x: length
  y: mass_ratio
  overlay_analytic: true
  formats:
  - png
