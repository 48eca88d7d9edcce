version: 1
charts:
- name: ch54-speed
  kind: critical-length-speed
  title: 'CH-54 with conex box: critical length vs airspeed (b = 1)'
  vehicle:
    preset: ch54
  speed:
    start: 20kt
    stop: 200kt
    num: 181
  overlay_analytic: true
  formats:
  - png
