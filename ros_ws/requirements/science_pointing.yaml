# Science pointing in nadir hold, stated as a mission requirement document states it: by the
# error indices of ECSS-E-ST-60-10C, each with its statistical interpretation (temporal: the
# fraction of one run's time) and its confidence. Version 1. Checked by `marsis sil` and
# `marsis analyze --requirements science_pointing.yaml`.
# Origins: [M] the project's choice, with how it was derived. The paper states no pointing
# figure beyond its doublet's +/-0.2 deg; it claims the booms add "negligible error to the
# mission science pointing accuracy and jitter", which these make checkable.
requirements:
  pointing:
    - {index: APE, axis: los, probability: 0.997, confidence: 0.95, max_arcsec: 360.0}
      # [M] 0.1 deg: a nadir instrument's footprint error of ~0.5 km from 300 km
    - {index: RPE, axis: los, window_s: 1.0, probability: 0.997, confidence: 0.95, max_arcsec: 2.0}
      # [M] the issue's example: 2 arcsec over 1 s, an exposure's smear below a pixel of HRSC's
      # 10 m at 300 km (7 arcsec)
    - {index: PDE, axis: los, window_s: 10.0, separation_s: 60.0, probability: 0.95, confidence: 0.95,
       max_arcsec: 30.0}
      # [M] the drift across a minute's strip
