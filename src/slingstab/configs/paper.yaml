# Cliff & Bailey (1975), Figs. 2, 3 and 5, regenerated from the linear model.
# Run: slingstab chart configs/paper.yaml   (writes outputs/<name>.png/.csv/.yaml)
version: 1
charts:
  - name: fig2a
    kind: stability-region
    subsystem: longitudinal
    title: "Fig. 2a  Longitudinal stability, b = 1, D/W = 0.1"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 161}
      length: {start: 1, stop: 800, num: 161}     # ℓ̂c(Eq. 13) ≈ 134..3000 here
      drag_weight: 0.1
      ballistic_ratio: 1
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]

  - name: fig2b
    kind: stability-region
    subsystem: longitudinal
    title: "Fig. 2b  Longitudinal stability, b = 1, D/W = 1.0"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 161}
      length: {start: 0.1, stop: 20, num: 161}    # ℓ̂c(Eq. 13) ≈ 1.9..15 for m̂ ≥ 0.1
      drag_weight: 1.0
      ballistic_ratio: 1
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]

  - name: fig3
    kind: critical-length
    subsystem: combined
    title: "Fig. 3  Critical length vs D/W, m̂ = 0.5 (b = 1)"
    grid:
      mass_ratio: 0.5
      drag_weight: {start: 0.01, stop: 10, num: 200, spacing: log}
      ballistic_ratio: 1
    formats: [png]

  - name: fig5a
    kind: stability-region
    subsystem: lateral
    title: "Fig. 5a  Lateral stability, D/W = 0.1"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 161}
      length: {start: 1, stop: 800, num: 161}
      drag_weight: 0.1
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]

  - name: fig5b
    kind: stability-region
    subsystem: lateral
    title: "Fig. 5b  Lateral stability, D/W = 1.0"
    grid:
      mass_ratio: {start: 0.02, stop: 3, num: 161}
      length: {start: 0.1, stop: 20, num: 161}
      drag_weight: 1.0
    x: length
    y: mass_ratio
    overlay_analytic: true
    formats: [png]
