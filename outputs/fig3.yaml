version: 1
charts:
- name: fig3
  kind: critical-length
  subsystem: combined
  title: Fig. 3  Critical length vs D/W, m̂ = 0.5 (b = 1)
  grid:
    mass_ratio: 0.5
    drag_weight:
      start: 0.01
      stop: 10
      num: 200
      spacing: log
    ballistic_ratio: 1
  formats:
  - png
