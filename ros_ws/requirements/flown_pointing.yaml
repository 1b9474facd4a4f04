# Pointing on the sensors Mars Express flew, stated over a campaign's cases (ECSS-E-ST-60-10C's
# ensemble and mixed interpretations: `marsis campaign report` judges them once for the
# campaign; a 100 s run alone is worth too few independent samples for a 99.7 % level at 95 %
# confidence, so they are not judged per case). Version 1.
# Origins: [M] the project's choice, with how it was derived.
requirements:
  pointing:
    - {index: AKE, axis: los, probability: 0.997, confidence: 0.95, interpretation: mixed, max_arcsec: 36.0}
      # [M] the knowledge of the line of sight to a tenth of the 0.1 deg APE budget
      # (science_pointing.yaml), 99.7 % of all times of all cases
    - {index: AKE, axis: los, probability: 0.95, confidence: 0.95, interpretation: ensemble, max_arcsec: 36.0}
      # [M] the same bound for 95 % of the cases at their worst instant
    - {index: APE, axis: los, probability: 0.997, confidence: 0.95, interpretation: mixed, max_arcsec: 360.0}
      # [M] science_pointing.yaml's 0.1 deg, here through the paper's 0.33 N m doublet (a test
      # input, not a science attitude): what the doublet does to the line of sight
    - {index: RPE, axis: los, window_s: 1.0, probability: 0.997, confidence: 0.95, interpretation: mixed,
       max_arcsec: 2.0}
      # [M] science_pointing.yaml's jitter bound, likewise through the doublet
