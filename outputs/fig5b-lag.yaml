version: 1
charts:
- name: fig5b-lag
  kind: stability-region
  subsystem: lateral
  title: 'Fig. 5b with a thrust lag: lateral, D/W = 1.0, b = 1'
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
    thrust_lag:
    - 0
    - 0.3
    - 3
  x: length
  y: mass_ratio
  formats:
  - png
