# The seed paper's case (sec. III, Table II): one DTU 10 MW in a uniform 9 m/s wind, tracking
# P_ref = 3.5 MW + 0.5 MW r(t) with the 40-minute grid-regulation test signal r, under a
# fore-aft thrust limit of 450 kN.
name: paper_uniform_9ms
description: DTU 10 MW, uniform 9 m/s, P_ref = 3.5 MW + 0.5 MW r(t), thrust limit 450 kN
turbine: ../turbines/dtu10mw.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 2400
control_step_s: 0.05
output_every: 2
seed: 1
thrust_margin: 0.0   # the paper tracks the limit itself
wind: 9.0
references:
  power_w:
    type: agc
    base: 3.5e6
    amplitude: 0.5e6
  thrust_limit_n: 450.0e3
