# Pointing performance: what every analysis of a run reports (marsis analyze, the SIL verdicts,
# the campaign rows), by the error indices of ECSS-E-ST-60-10C. Version 1. Angles: arcsec in
# the results; windows and separations in seconds.
# Sources: [S] spacecraft.yaml's body axes (Y nadir); [E] ECSS-E-ST-60-10C (15 Nov 2008),
# the indices and their temporal interpretation; [A] an assumption of this project.
version: 1
# the line of sight the indices' 'los' axis reads: the nadir instruments' boresight, body +Y [S]
boresight_body: [0.0, 1.0, 0.0]
indices:
  # the absolute performance error of each axis and of the line of sight, 99.7 % of the time [E]
  - {index: APE, axis: roll, probability: 0.997, confidence: 0.95}
  - {index: APE, axis: pitch, probability: 0.997, confidence: 0.95}
  - {index: APE, axis: yaw, probability: 0.997, confidence: 0.95}
  - {index: APE, axis: los, probability: 0.997, confidence: 0.95}
  # the jitter over 1 s (an image's exposure scale [A]) and the drift between 10 s windows a
  # minute apart [A]
  - {index: RPE, axis: pitch, window_s: 1.0, probability: 0.997, confidence: 0.95}
  - {index: RPE, axis: los, window_s: 1.0, probability: 0.997, confidence: 0.95}
  - {index: PDE, axis: los, window_s: 10.0, separation_s: 60.0, probability: 0.95, confidence: 0.95}
  # the knowledge error, where the run records the software's estimate (sensors: flown) [E]
  - {index: AKE, axis: los, probability: 0.997, confidence: 0.95}
