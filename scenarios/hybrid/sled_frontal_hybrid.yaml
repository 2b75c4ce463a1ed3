# Hybrid AM50 occupant (FE torso at 20 mm + URDF limbs and head) on a rigid sled bench with knee and
# foot supports: gravity settling into the seat, then the 20 g frontal sled pulse of
# scenarios/multibody/sled_frontal.yaml. Format: docs/input-format.md ("Hybrid occupant scenarios").
# Vehicle frame W = the torso frame T of the meshed torso (x forward, y left, z up; origin at the
# midpoint of the hip joint centres; the torso stays upright as meshed). Geometry (20 mm mesh):
# torso base z = -0.040 (flat), buttocks/lower back x = -0.100 (z 0..0.14); hips and knees at
# 90 deg: thighs horizontal, underside z = -0.075, knee front x = 0.473, soles z = -0.506; every
# support 2 mm away at t = 0. The bench is stepped: in the hybrid the torso's base lies 35 mm above
# the thighs' underside, so the pan under the buttocks touches only the FE torso (bodies: [pelvis]:
# a URDF torso link = the FE torso) and the thigh support only the thighs. Arms hang at the sides.
# Units SI, angles in degrees.
title: hybrid AM50 on a rigid frontal sled bench, settling + 20 g trapezoid
# Organ contacts for the crash run (docs/torso-model.md, "Organ contact energy"): organs one element
# thick at 20 mm share nodes (min_sliding_interior: fewer than 5 % interior voxels), the others
# slide with a soft-material floor and normal damping (ASSUMED, calibrated on this run: floor
# 1e-4 / 3e-4 / 1e-3 without damping stopped at 102 / 104 / 38 ms of the pulse, 1e-4 with damping
# 0.2 at 149.6 ms; 1e-4 with 0.3 ran the whole 150 ms after 120 ms of settling but stopped at 98 ms
# after 50 ms; 5e-5 with 0.3 runs the whole pulse after 35, 50 and 120 ms of settling).
model:
  hybrid: {element_size_mm: 20, min_sliding_interior: 0.05, organ_contact: {soft_scale: 5.0e-5, damping_ratio: 0.3}}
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
