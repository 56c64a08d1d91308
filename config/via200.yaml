# VIA-200 stratospheric airship: the model of Kim et al. (ascent-trajectory paper) as the
# project implements it. Units are in each key's suffix; angles in degrees here, radians in code.
# The same file feeds `ascent_plan` and the ROS node. Every key is required.

airship:
  mass_kg: 21726.0              # Table 2, maximum take-off weight
  volume_m3: 265746.0           # Table 2, envelope volume; Vol^(2/3) = 4133 m^2 reference area
  buoyancy_to_weight: 0.97      # Table 1; constant with altitude (Sec. III.C)
  added_mass_per_density_m3: [2.1391e4, 2.4363e5, 2.4363e5]  # Eq. 13 diagonal, times rho (Eq. 5)
  thrust_power_w: 100000.0      # Table 2, available power of thrust
  propeller_efficiency: 0.7     # Sec. III.B
  motor_efficiency: 0.9         # Sec. III.B
  gravity_mps2: 9.80665

aerodynamics:                   # Eq. 10, ascending powers of alpha in radians
  lift_coefficients: [0.0118, 0.9211, -0.3248, 1.2231, 0.5903]
  drag_coefficients: [0.040, 0.0334, 1.2248, 0.0662, 0.340]

atmosphere:                     # ISA, Sec. III.D (layers fixed: -6.5 K/km, isothermal, +1 K/km)
  sea_level_temperature_k: 288.15
  sea_level_pressure_pa: 101325.0
  gas_constant_j_per_kg_k: 287.05

thrust_table:                   # grid of the trimmed-flight T_max(h, gamma) (Fig. 5)
  altitude_min_m: 0.0
  altitude_max_m: 26000.0
  altitude_step_m: 500.0
  gamma_min_deg: -10.0
  gamma_max_deg: 10.0
  gamma_step_deg: 1.0

wind:
  default: jet_stream           # none | jet_stream | profile:<name>
  smoothing_scale_m: 2000.0     # tabulated profiles are smoothed over this vertical scale (knot spacing of a
                                # least-squares spline) before planning; 0: the raw profile (docs/WINDS.md)
  jet_stream:                   # Eq. 16, fall season; h_bar = (h - mean) / std
    mean_altitude_m: 12135.0
    std_altitude_m: 9022.0
    valid_min_m: 0.0            # outside the fit's data range the end value is held
    valid_max_m: 26000.0
    east_coefficients: [42.6254, -4.4017, -73.9562, 6.3696, 50.2420, -9.1512, -12.5587, 3.770]
    north_coefficients: [4.5189, -3.3630, -7.6892, 17.7469, 12.8161, -16.180, -4.8683, 4.5571]
  profiles:                     # named tabulated profiles (monotone cubic in altitude)
    paper_fall_2km:             # Eq. 16 sampled every 2 km (python3 in docs/MODEL.md), rounded to 1 mm/s
      altitude_m: [0, 2000, 4000, 6000, 8000, 10000, 12000, 14000, 16000, 18000, 20000, 22000, 24000, 26000]
      east_mps: [-0.413, 7.844, 11.885, 19.996, 30.764, 39.603, 42.675, 38.699, 29.16, 17.407, 7.144, 0.814, -1.619, -3.007]
      north_mps: [0.002, 2.719, 1.58, 1.975, 3.565, 4.7, 4.567, 3.669, 3.243, 4.225, 6.364, 8.075, 7.669, 6.52]

site:                           # the launch site; the planner's altitudes are above it (h = 0 on the ground)
  elevation_m: 0.0              # m above sea level, when neither the request nor a sounding's station gives one

constraints:                    # Eq. 26 and the two optional limits of MODEL-NOTES
  altitude_min_m: 0.0
  altitude_max_m: 24000.0       # ceiling, m above sea level (above the site: this minus site.elevation_m)
  speed_min_mps: 0.0
  speed_max_mps: 30.81
  climb_rate_max_mps: 8.0
  throttle_min: 0.0
  throttle_max: 1.0
  alpha_max_deg: 16.0
  bank_max_deg: 5.0
  north_min_m: -224000.0
  north_max_m: 448000.0
  east_min_m: -278000.0
  east_max_m: 185000.0
  gamma_max_deg: 10.0           # used when a scenario enables the flight-path-angle limit
  propulsive_power_max_w: 63000.0  # used when a scenario enables the power bound (T V)

initial_state:                  # Eq. 24
  speed_mps: 8.184
  gamma_deg: 0.0
  heading_deg: 270.0
  north_m: 0.0
  east_m: 0.0
  altitude_m: 0.0

target:                         # Eq. 25 (heading met modulo 360 deg)
  altitude_m: 20000.0
  north_m: 0.0
  east_m: 0.0
  heading_deg: 270.0
  gamma_deg: 0.0
