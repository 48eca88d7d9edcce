version: 1
charts:
- name: growth-rate-b07
  kind: growth-rate
  subsystem: combined
  title: Largest growth rate, D/W = 1, b = 0.7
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
    ballistic_ratio: 0.7
  x: length
  y: mass_ratio
  formats:
  - png
