# The hybrid sled of sled_frontal_hybrid.yaml (same bench, posture, settling and 20 g pulse) with the
# torso's organ boundaries meshed with shared nodes (`organ_interfaces: shared`, models::MeshOptions):
# a named simplification in which the torso deforms as one continuum and organs cannot slide inside
# it. At 20 mm many organs are one or two elements thick; the sliding contacts carry the unbelted
# 20 g pulse only with the calibrated crash settings of sled_frontal_hybrid.yaml, with a small
# margin (docs/torso-model.md, "Organ contact energy"). This variant runs the whole 150 ms pulse
# robustly (any settling time), e.g. for the coupled energy balance (tests/app/check_run_hybrid_pulse.sh).
# Frames, geometry and units as in sled_frontal_hybrid.yaml (W = torso frame T: x forward, y left,
# z up; SI units, angles in degrees).
title: hybrid AM50 (organs on shared nodes) on a rigid frontal sled bench, settling + 20 g trapezoid
model:
  hybrid: {element_size_mm: 20, organ_interfaces: shared}
posture_deg: {hip_l_flexion: 90, hip_r_flexion: 90, knee_l_flexion: 90, knee_r_flexion: 90,
              elbow_l_flexion: 5.7, elbow_r_flexion: 5.7}
passive_neutral: posture      # muscle tone holds the initial posture (passive spring neutral)
gravity_mps2: [0, 0, -9.80665]
pulse: {csv: ../multibody/sled_pulse_20g.csv, x_column: time_ms, y_column: decel_g, x_scale: 1.0e-3,
        y_scale: -9.80665, axis: [1, 0, 0]}
contact_defaults: {stiffness: 1.5e6, exponent: 1.5, damping_s_per_m: 2.0, friction: 0.5}
interior:
  - {name: seat_pan, shape: box, size_m: [0.40, 0.30, 0.10], position_m: [-0.05, 0, -0.092], bodies: [pelvis]}
  - {name: thigh_support, shape: box, size_m: [0.40, 0.32, 0.10], position_m: [0.25, 0, -0.127], bodies: [thigh_l, thigh_r]}
  - {name: seat_back, shape: box, size_m: [0.10, 0.50, 0.60], position_m: [-0.152, 0, 0.30]}
  - {name: floor, shape: box, size_m: [0.80, 0.60, 0.05], position_m: [0.45, 0, -0.533], bodies: [foot_l, foot_r, shank_l, shank_r]}
  - {name: knee_support, shape: box, size_m: [0.06, 0.50, 0.20], position_m: [0.505, 0, -0.05], stiffness: 3.0e6,
     bodies: [thigh_l, thigh_r, shank_l, shank_r]}
  - {name: foot_stop, shape: box, size_m: [0.05, 0.60, 0.15], position_m: [0.66, 0, -0.45], bodies: [foot_l, foot_r]}
torso_contact: {penalty_scale: 1.0, damping_ratio: 0.1}
settling: {time_s: 0.12, damping_per_s: 30, kinetic_reset_fraction: 0.9, rest_ke_fraction: 0.1,
           rest_speed_mps: 0.01, rest_check_s: 2.0e-3, rest_checks: 3}
controls: {end_time_s: 0.15, output_interval_s: 5.0e-4, field_interval_s: 0.01}
