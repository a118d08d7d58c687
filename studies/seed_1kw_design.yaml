# yaml-language-server: $schema=../schemas/design.schema.json
# Quasi-static design of the seeds' 1 kW station (seed 000 §3.1, seed 001 §3) with sailopt's
# consistent cycle model: maximise AEP under a cost budget at a 3–4 m/s site (Rayleigh mean
# 3.5 m/s), tilt limit β = 10°. Values the papers do not give are marked ASSUMPTION.
name: seed_1kw_design
kind: design
description: >
  Sail, mast, platform, springs, PTO and per-bin schedule of one to two torus sails chosen by
  IPOPT for the largest AEP within a cost budget; every constraint named, duals as sensitivities.
site:
  air_density_kg_m3: 1.225
  shear: {law: power, exponent: 0.142857, reference_height_m: 10.0}
  wind: {distribution: rayleigh, mean_m_s: 3.5}
  iec_class: IV                     # V_ref 30 m/s, V_e50 = 42 m/s (IEC 61400-2)
objective: aep
n_sails: [1, 2]
n_starts: 6                         # the NLP is non-convex: six start designs per sail count, best kept
start_sampling: space_filling       # the study's start and 5 Sobol draws of the bounds box and schedule: of 32 such starts
                                    # (sailopt bench design_global_starts) 11 (1 sail) and 20 (2 sails) reach the best basin;
                                    # 4 perturbed starts kept a 1-sail end 2.3 % below it
n_wind_directions: 12
aerodynamics: {model: fitted, stall_model: data}   # fitted to the disc- and ring-wing data (issue 19); its scenarios and sensitivities are reported (README)
bins: {first_m_s: 1.0, last_m_s: 12.0, width_m_s: 0.5}   # 12 m/s: ASSUMPTION, fold above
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
