# Optimal-ascent scenarios. The four cases of the paper's Table 3, and the variants MODEL-NOTES
# asks to report. Each scenario starts from via200.yaml's initial state, target and constraints;
# `target`, `initial_state` and `constraints` here override single keys of those.
#   xi, eta      weights of t_f and of the control energy integral in Eq. 23
#   wind         none | jet_stream | profile:<name>
#   gamma_limit  |gamma| <= constraints.gamma_max_deg (thrust-model domain, Sec. III.B)
#   power_limit  T V <= constraints.propulsive_power_max_w (63 kW of thrust power)
default: case2
scenarios:
  case1:
    description: "Table 3 case 1: minimum time, no jet stream"
    xi: 1.0
    eta: 0.0
    wind: none
    gamma_limit: true
    power_limit: false
  case2:
    description: "Table 3 case 2: minimum time, jet stream"
    xi: 1.0
    eta: 0.0
    wind: jet_stream
    gamma_limit: true
    power_limit: false
  case3:
    description: "Table 3 case 3: minimum time + energy (eta = 1), jet stream"
    xi: 1.0
    eta: 1.0
    wind: jet_stream
    gamma_limit: true
    power_limit: false
  case4:
    description: "Table 3 case 4: minimum time + energy (eta = 100), jet stream"
    xi: 1.0
    eta: 100.0
    wind: jet_stream
    gamma_limit: true
    power_limit: false
  case1_free_gamma:
    description: "case 1 without the flight-path-angle limit (Eq. 26 only)"
    xi: 1.0
    eta: 0.0
    wind: none
    gamma_limit: false
    power_limit: false
  case2_free_gamma:
    description: "case 2 without the flight-path-angle limit (Eq. 26 only)"
    xi: 1.0
    eta: 0.0
    wind: jet_stream
    gamma_limit: false
    power_limit: false
  case2_power:
    description: "case 2 with the propulsive power bound T V <= 63 kW"
    xi: 1.0
    eta: 0.0
    wind: jet_stream
    gamma_limit: true
    power_limit: true
