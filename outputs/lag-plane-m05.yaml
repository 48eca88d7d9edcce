version: 1
charts:
- name: lag-plane-m05
  kind: stability-region
  subsystem: combined
  title: Stability vs tether length and thrust lag, m̂ = 0.5, D/W = 1, b = 1
  grid:
    mass_ratio: 0.5
    length:
      start: 0.3
      stop: 3000
      num: 161
      spacing: log
    drag_weight: 1.0
    ballistic_ratio: 1
    thrust_lag:
      start: 0.001
      stop: 1000
      num: 121
      spacing: log
  x: length
  y: thrust_lag
  formats:
  - png
