# A whole orbit (9.75 h: orbit.yaml's 250 x 15 000 km, the paper's; Mars Express's own was 6.7 h
# from 2006, 298 x 10 107 km) of nadir hold at 1 Hz on the sensors Mars Express flew, no disturbance
# but gravity gradient: what pointing and knowledge the flown sensors and the on-board estimate
# give over an orbit, by the ECSS indices (marsis analyze; ros_ws/requirements/science_pointing.yaml).
# The flight software reads the gyros' delta angles, each star tracker and each sun sensor once
# per 1 s cycle (sample_rate_hz and update_rate_hz 1.0 here: the gyros' angles accumulated over
# the cycle, the trackers' 2 Hz output sampled at it); a tracker whose boresight passes the Sun
# or the lit Mars disc gives no attitude for a while, and the estimate propagates on the gyros.
# The calibrated vehicle with 2 % structural damping, as the paper's scenarios.
name: flown_nadir_orbit
duration_s: 35096.0           # one orbit: 2 pi sqrt(a^3 / mu) = 35 096 s for 250 x 15 000 km
step_s: 1.0
mode: lockstep
sensors: flown
out_dir: bags
params_dir: ../config
wall_timeout_s: 3600
nodes:
  recorder: {params: [recorder.yaml]}
  plant: {params: [timing.yaml, spacecraft.yaml, orbit.yaml, plant.yaml, booms_calibrated.yaml, vehicle_calibrated.yaml]}
  sensors:
    params: [timing.yaml, orbit.yaml, sensors.yaml]
    overrides:
      gyros: {sample_rate_hz: 1.0}
      star_trackers:
        str_a: {update_rate_hz: 1.0}
        str_b: {update_rate_hz: 1.0}
      sun_sensors:
        css_plus_x: {update_rate_hz: 1.0}
        css_minus_x: {update_rate_hz: 1.0}
  adcs: {params: [timing.yaml, spacecraft.yaml, adcs_inertia_calibrated.yaml, adcs.yaml]}
