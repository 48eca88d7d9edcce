version: 1
charts:
- name: critical-length-lag
  kind: critical-length-lag
  title: Critical length vs thrust lag, D/W = 1, b = 1
  grid:
    mass_ratio:
    - 0.1
    - 0.5
    - 1.0
    - 2.0
    drag_weight: 1.0
    ballistic_ratio: 1
    thrust_lag:
      start: 0.001
      stop: 1000
      num: 61
      spacing: log
  formats:
  - png
