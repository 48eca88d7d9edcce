version: 1
charts:
- name: ch54-region
  kind: stability-region-speed
  subsystem: combined
  vehicle:
    preset: ch54
    helicopter_drag_area: 50ft^2
  speed:
    start: 20kt
    stop: 160kt
    num: 71
  tether:
    start: 50ft
    stop: 50000ft
    num: 121
    spacing: log
  formats:
  - png
