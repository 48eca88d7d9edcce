# Beyond the paper (issue 12): how the thrust law sets every instability.
# τ̂ = τ g/v is the time constant with which the thrust axes follow the flight path:
# 0 = the paper (thrust in flight-path axes), inf = thrust fixed in inertial axes.
# Run: slingstab chart configs/thrust-lag.yaml   (writes outputs/<name>.png/.csv/.yaml)
version: 1
charts:
  - name: lag-plane-m05
    kind: stability-region
    subsystem: combined
    title: "Stability vs tether length and thrust lag, m̂ = 0.5, D/W = 1, b = 1"
    grid:
      mass_ratio: 0.5
      length: {start: 0.3, stop: 3000, num: 161, spacing: log}
      drag_weight: 1.0
      ballistic_ratio: 1
      thrust_lag: {start: 0.001, stop: 1000, num: 121, spacing: log}
    x: length
    y: thrust_lag
    formats: [png]

  - name: lag-plane-ch54
    kind: stability-region
    subsystem: combined
    title: "CH-54 (m̂ = 46.6/620, D/W = 1.54, b = 1): stability vs tether length and thrust lag"
    grid:
      mass_ratio: 0.0751612903
      length: {start: 1, stop: 10000, num: 161, spacing: log}
      drag_weight: 1.54
      ballistic_ratio: 1
      thrust_lag: {start: 0.001, stop: 1000, num: 121, spacing: log}
    x: length
    y: thrust_lag
    formats: [png]

  - name: fig2b-lag
    kind: stability-region
    subsystem: longitudinal
    title: "Fig. 2b with a thrust lag: longitudinal, b = 1, D/W = 1.0"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 121}
      length: {start: 0.1, stop: 20, num: 121}
      drag_weight: 1.0
      ballistic_ratio: 1
      thrust_lag: [0, 0.3, 3]
    x: length
    y: mass_ratio
    formats: [png]

  - name: fig5b-lag
    kind: stability-region
    subsystem: lateral
    title: "Fig. 5b with a thrust lag: lateral, D/W = 1.0, b = 1"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 121}
      length: {start: 0.1, stop: 20, num: 121}
      drag_weight: 1.0
      thrust_lag: [0, 0.3, 3]
    x: length
    y: mass_ratio
    formats: [png]

  - name: critical-length-lag
    kind: critical-length-lag
    title: "Critical length vs thrust lag, D/W = 1, b = 1"
    grid:
      mass_ratio: [0.1, 0.5, 1.0, 2.0]
      drag_weight: 1.0
      ballistic_ratio: 1
      thrust_lag: {start: 0.001, stop: 1000, num: 61, spacing: log}
    formats: [png]
