# Nadir hold at 10 Hz on the flown sensors with the star trackers blinded for a while (stray
# light, a star tracker's failure, the blinding of ESOC's 2007 contingency report): str_a from
# 120 s to 480 s, str_b from 240 s to 360 s, so that for two minutes the flight software has
# no star tracker at all and propagates its estimate on the gyros alone; its covariance grows
# as their random walks say, and both trackers' return pulls the estimate back (the bag's
# /marsis/adcs/estimate holds it; marsis analyze gives the knowledge error, AKE).
name: flown_blinded_tracker
duration_s: 600.0
step_s: 0.1
mode: lockstep
sensors: flown
out_dir: bags
params_dir: ../config
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  sensors:
    params: [timing.yaml, orbit.yaml, sensors.yaml]
    overrides:
      star_trackers:
        str_a: {blinded_from_s: 120.0, blinded_until_s: 480.0}
        str_b: {blinded_from_s: 240.0, blinded_until_s: 360.0}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml]}
