# yaml-language-server: $schema=../schemas/design.schema.json
# Design of the seeds' 1 kW station (seed 000 §3.1, seed 001 §3) with the PERIODIC power model:
# each wind bin's orbit of the controlled tilt dynamics by collocation (free period), under the
# same phase-locked windage law and preload the quasi-static model and the 3-D verification use
# (issue 15), its closed-loop Floquet multiplier bounded by Liouville's formula; started from the
# quasi-static optimum, whose power curve the report shows alongside. Maximise AEP under a cost
# budget at a 3–4 m/s site (Rayleigh mean 3.5 m/s), tilt limit β = 10°. `sailopt run` re-simulates
# the chosen design in the consistent 3-D model (steady bins, IEC NTM and EOG runs); the headline
# AEP is the 3-D one. Values the papers do not give are marked ASSUMPTION.
name: seed_1kw_design_periodic
kind: design
description: >
  Sail, mast, platform, springs, PTO and each bin's periodic orbit, windage ceiling and preload
  of two torus sails chosen by IPOPT for the largest AEP within a cost budget; every constraint
  family named, duals as sensitivities; `sailopt check` re-simulates every orbit and its Floquet
  multipliers and re-runs the 3-D verification.
site:
  air_density_kg_m3: 1.225
  shear: {law: power, exponent: 0.142857, reference_height_m: 10.0}
  wind: {distribution: rayleigh, mean_m_s: 3.5}
  iec_class: IV                     # V_ref 30 m/s, V_e50 = 42 m/s (IEC 61400-2)
objective: aep
power_model: periodic
n_starts: 3                         # the periodic NLP is non-convex: three homotopies, best kept
periodic: {n_intervals: 16, degree: 3, period_min_s: 1.0, period_max_s: 12.0,
           tilt_rate_max_rad_s: 20.0}
n_sails: [2]                        # the quasi-static study finds 2 best; one NLP per count
n_wind_directions: 12
aerodynamics: {model: fitted, stall_model: data}   # fitted to the disc- and ring-wing data (issue 19); scenario AEPs from its quasi-static twin (README)
bins: {first_m_s: 1.0, last_m_s: 12.0, width_m_s: 1.0}   # 12 m/s: ASSUMPTION, fold above
bounds:
  outer_diameter_m: [2.0, 8.0]      # 8 m: largest practical sail (as in seed_1kw_sizing)
  inner_diameter_m: [0.3, 2.5]
  section_height_m: [0.3, 1.0]      # ASSUMPTION: buildable sections
  mast_length_m: [4.0, 12.0]
  upper_side_m: [0.6, 2.0]
  lower_side_m: [1.0, 3.0]
  platform_height_m: [0.5, 2.0]
  stiffness_N_m: [1000.0, 1000000.0]
  damping_N_s_m: [1.0, 100000.0]
  leg_force_static_N: [0.0, 1000000.0]
  leg_rate_max_m_rad: [0.0, 20.0]
  windage: [0.1, 1.0]
  preload_m: [0.0, 0.3]
limits:
  leg_length_min_m: 0.5
  leg_length_max_m: 3.0
  leg_force_rating_N: 200000.0         # ASSUMPTION
  spring_stroke_m: 0.3              # ASSUMPTION
  condition_number_max: 100.0
  cost_budget: 5000.0               # cost units of the proxy (ASSUMPTION)
  mass_max_kg: 1000.0
  tilt_deg: 10.0                    # β ≈ 10°, seed 000 §3.1
  load_safety_factor: 1.35          # IEC 61400-2, aeroelastic-model route
  windage_rate_max_per_s: 0.5       # ASSUMPTION: inflate/vent from 10 % to 100 % in 1.8 s
