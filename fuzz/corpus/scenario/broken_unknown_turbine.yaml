name: broken
farm: ../farms/row3_7d.yaml
controller: ../controllers/dtu10mw.yaml
duration_s: 10
control_step_s: 0.05
seed: 1
wind: {speed_m_s: [9], direction_deg: 270}
references:
  turbines:
    - id: 9
