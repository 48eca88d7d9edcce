version: 1
charts:
- name: ch54-speed-f50
  kind: critical-length-speed
  title: CH-54 with conex box and helicopter drag area 50 ft²
  vehicle:
    preset: ch54
    helicopter_drag_area: 50ft^2
  speed:
    start: 20kt
    stop: 200kt
    num: 181
  overlay_analytic: true
  formats:
  - png
