#!/usr/bin/env bash
# End-to-end: `occusim run` on the hybrid sled scenario (scenarios/hybrid/sled_frontal_hybrid.yaml),
# shortened to a CI size with --settle-time 0.035 --end-time 0.01 (35 ms of settling, 10 ms of the
# 20 g pulse: ~9000 FE steps at 20 mm, about 40-100 s on 1 thread), writes every output file with
# its documented columns, every value finite, and passes physical sanity checks:
#  - settle.csv: time runs from -0.035 s to 0; the seat carries load at the end (FE seat and
#    multibody contacts both > 0); no penetration above 10 mm;
#  - channels.csv: pulse time 0 .. 0.01 s; head CG acceleration below 50 g (a 10 g ramp in 10 ms);
#  - interfaces.csv: five interfaces, finite loads; summary.txt states the mass (78 kg +- 1 %);
#  - energies.csv / analytic_bodies.csv (FE torso, seat forces) and results.pvd written;
#  - bad input: an unknown element size, a missing pulse file and an organ contact floor above
#    0.125 are refused with file:line.
set -euo pipefail
exe="$1"; src="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
"$exe" run "$src/scenarios/hybrid/sled_frontal_hybrid.yaml" --settle-time 0.035 --end-time 0.01 --threads 1 \
  --out "$out/hy" > "$out/log.txt" 2>&1 || { cat "$out/log.txt"; exit 1; }
cat "$out/log.txt"
for f in settle channels poses joints contacts interfaces energies analytic_bodies; do test -s "$out/hy/$f.csv"; done
test -s "$out/hy/results.pvd"
test -s "$out/hy/summary.txt"
python3 - "$out/hy" <<'PY'
import csv, math, sys
d = sys.argv[1]
def table(name):
    rows = list(csv.reader(open(f"{d}/{name}")))
    head = rows[0]
    for r in rows[1:]:
        assert len(r) == len(head), f"{name}: ragged row"
    return head, rows[1:]
def col(head, rows, c):
    i = head.index(c)
    return [float(r[i]) for r in rows]
need = {
  "settle.csv": ["time_s", "kinetic_J", "rest_speed_mps", "seat_fe_fz_N", "seat_mb_fz_N", "seat_fz_over_weight",
                 "fe_penetration_m", "mb_penetration_m", "damping"],
  "channels.csv": ["time_s", "head_ax_H_mps2", "head_az_H_mps2", "head_wy_H_radps", "upper_neck_tension_N",
                   "femur_l_fz_N", "tibia_r_mx_Nm"],
  "poses.csv": ["time_s", "head_x_W_m", "foot_r_z_W_m"],
  "joints.csv": ["time_s", "knee_l_flexion_rad", "knee_l_flexion_on_stop"],
  "interfaces.csv": ["time_s", "shoulder_l_fx_N", "hip_r_work_fe_J", "neck_base_mz_Nm", "balance_error"],
  "energies.csv": ["time_s", "kinetic_J", "internal_J"],
  "analytic_bodies.csv": ["time_s", "seat_pan_fz_N", "seat_back_fx_N"],
}
for name, cols in need.items():
    head, rows = table(name)
    missing = [c for c in cols if c not in head]
    assert not missing, f"{name}: missing columns {missing} (have {head[:12]} ...)"
    assert len(rows) >= 5, f"{name}: {len(rows)} rows"
    for r in rows:
        bad = [head[i] for i, x in enumerate(r) if head[i] != "controlling_part" and not math.isfinite(float(x))]
        assert not bad, f"{name}: non-finite values in {bad[:5]}"
h, r = table("settle.csv")
t = col(h, r, "time_s")
assert abs(t[0] + 0.035) < 1e-9 and abs(t[-1]) < 2e-5, f"settle.csv: time {t[0]} .. {t[-1]}, expected -0.035 .. 0"
assert col(h, r, "seat_fe_fz_N")[-1] > 50, "the FE torso does not sit on the seat pan"
assert col(h, r, "seat_mb_fz_N")[-1] > 20, "the thighs / feet carry no load"
assert max(col(h, r, "fe_penetration_m") + col(h, r, "mb_penetration_m")) < 0.010, "penetration above 10 mm"
h, r = table("channels.csv")
t = col(h, r, "time_s")
assert abs(t[0]) < 2e-5 and abs(t[-1] - 0.01) < 2e-5, f"channels.csv: time {t[0]} .. {t[-1]}, expected 0 .. 0.01"
a = [math.sqrt(x * x + y * y + z * z) for x, y, z in zip(col(h, r, "head_ax_H_mps2"), col(h, r, "head_ay_H_mps2"),
                                                         col(h, r, "head_az_H_mps2"))]
assert max(a) < 50 * 9.80665, f"head acceleration {max(a) / 9.80665:.1f} g in a 10 g ramp"
h, r = table("interfaces.csv")
assert sum(1 for c in h if c.endswith("_fx_N")) == 5, "expected five interfaces"
s = open(f"{d}/summary.txt").read()
import re
m = float(re.search(r"mass ([0-9.]+) kg", s).group(1))
assert abs(m / 78.06 - 1) < 0.01, f"mass {m} kg"
print("run hybrid: ok")
PY
# Bad input: unknown element size, missing pulse file: file and line named, exit code 2.
sed 's/element_size_mm: 20/element_size_mm: 15/' "$src/scenarios/hybrid/sled_frontal_hybrid.yaml" > "$out/bad_size.yaml"
sed -i "s#\.\./multibody/sled_pulse_20g.csv#$src/scenarios/multibody/sled_pulse_20g.csv#" "$out/bad_size.yaml"
set +e
msg="$("$exe" run "$out/bad_size.yaml" --out "$out/x" 2>&1)"; rc=$?
set -e
echo "$msg"
test "$rc" -eq 2
echo "$msg" | grep -q "bad_size.yaml:20: model: hybrid: element_size_mm must be 20, 10 or 5"
sed 's#\.\./multibody/sled_pulse_20g.csv#no_such_pulse.csv#' "$src/scenarios/hybrid/sled_frontal_hybrid.yaml" > "$out/bad_pulse.yaml"
set +e
msg="$("$exe" run "$out/bad_pulse.yaml" --out "$out/y" 2>&1)"; rc=$?
set -e
echo "$msg"
test "$rc" -eq 2
echo "$msg" | grep -q "bad_pulse.yaml:25: pulse: .*no_such_pulse.csv"
sed 's/soft_scale: 5.0e-5/soft_scale: 0.5/' "$src/scenarios/hybrid/sled_frontal_hybrid.yaml" > "$out/bad_oc.yaml"
set +e
msg="$("$exe" run "$out/bad_oc.yaml" --out "$out/w" 2>&1)"; rc=$?
set -e
echo "$msg"
test "$rc" -eq 2
echo "$msg" | grep -q "bad_oc.yaml:20: model: hybrid: organ_contact: soft_scale must be in \[0, 0.125\]"
echo "run hybrid: bad input ok"
