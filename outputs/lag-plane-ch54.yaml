version: 1
charts:
- name: lag-plane-ch54
  kind: stability-region
  subsystem: combined
  title: 'CH-54 (m̂ = 46.6/620, D/W = 1.54, b = 1): stability vs tether length and
    thrust lag'
  grid:
    mass_ratio: 0.0751612903
    length:
      start: 1
      stop: 10000
      num: 161
      spacing: log
    drag_weight: 1.54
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
