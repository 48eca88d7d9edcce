# How the ballistic ratio b = (K_H/M)/(K_L/m) moves the boundaries (the paper treats b = 1 only).
# Longitudinal: the static boundary is ℓ̂c,lon(b), shorter than Eq. (13) for b < 1, longer for b > 1.
# Combined: the vehicle is stable only where both subsystems are.
version: 1
charts:
  - name: general-b-longitudinal
    kind: stability-region
    subsystem: longitudinal
    title: "Longitudinal stability for b ≠ 1, D/W = 1"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 121}
      length: {start: 0.1, stop: 20, num: 121}
      drag_weight: 1.0
      ballistic_ratio: [0.25, 1, 4]
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]

  - name: general-b-combined
    kind: stability-region
    subsystem: combined
    title: "Combined (longitudinal and lateral) stability for b ≠ 1, D/W = 1"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 121}
      length: {start: 0.1, stop: 20, num: 121}
      drag_weight: 1.0
      ballistic_ratio: [0.25, 1, 4]
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]

  - name: growth-rate-b07
    kind: growth-rate
    subsystem: combined
    title: "Largest growth rate, D/W = 1, b = 0.7"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 121}
      length: {start: 0.1, stop: 20, num: 121}
      drag_weight: 1.0
      ballistic_ratio: 0.7
    x: length
    y: mass_ratio
    formats: [png]
