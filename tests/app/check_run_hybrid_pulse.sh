#!/usr/bin/env bash
# The whole 150 ms crash pulse on the hybrid occupant with a deformable FE torso (issue 6, "Energy
# at the interfaces"), two runs of `occusim run` (20 mm torso, unbelted, 20 g sled pulse):
#  (a) scenarios/hybrid/sled_frontal_hybrid_shared.yaml: organ boundaries on shared nodes, settling
#      shortened to 50 ms (~23 000 FE steps, 1.5-2 min on 2 threads);
#  (b) scenarios/hybrid/sled_frontal_hybrid.yaml as it is: the seed's sliding organ contacts with
#      the scenario's crash settings (organs one element thick glued, floor 5e-5, damping 0.3),
#      full 120 ms settling (~32 000 steps, ~3 min on 1 thread). Its margin is small (neighbouring
#      settings stop before the end of the pulse: docs/torso-model.md), so this run also guards
#      the organ contacts' robustness: a change that breaks it shows here.
# Asserted for each:
#  - the run reaches the end of the pulse (channels.csv to 0.15 s) without an error;
#  - per interface (shoulders, hips, neck base), over the pulse phase: the work done on the FE side
#    equals the work received by the multibody side within 1 % of its largest |W| (interfaces.csv
#    <name>_work_fe_J and _work_mb_J, differences from the pulse start);
#  - the whole model's energy balance error (interfaces.csv balance_error: total energy change minus
#    the external work, over max(|E0|, |W_ext|, kinetic)) below 2 % at every output;
#  - the knee support stops the pelvis (the interfaces carry kN: largest hip force > 1 kN) and the
#    FE torso deforms (internal energy at the end > 1 J), so the load reaches the torso.
# And an unknown organ_interfaces value is refused (file:line).
# Measured 2026-12-18: (a) worst pairing 6.3e-4 (neck base, 0.23 J of 361 J), balance error max
# 1.7e-2 (at the pulse start, from the damped settling), +3.6e-5 at the end; (b) worst pairing
# 6.8e-4 (neck base, of 363 J), balance max 1.6e-2, +4.8e-5 at the end.
set -euo pipefail
exe="$1"; src="$2"; out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
check() {  # scenario, output dir, occusim options
local scen="$1" dir="$2"; shift 2
"$exe" run "$src/scenarios/hybrid/$scen" "$@" --out "$dir" > "$dir.log" 2>&1 || { cat "$dir.log"; exit 1; }
cat "$dir.log"
python3 - "$dir" <<'PY'
import csv, math, sys
d = sys.argv[1]
def table(name):
    rows = list(csv.reader(open(f"{d}/{name}")))
    return rows[0], [[float(x) for x in r] for r in rows[1:]]
def col(head, rows, c):
    i = head.index(c)
    return [r[i] for r in rows]
h, r = table("channels.csv")
t = col(h, r, "time_s")
assert abs(t[-1] - 0.15) < 2e-5, f"channels.csv ends at {t[-1]} s, expected the end of the 150 ms pulse"
h, r = table("interfaces.csv")
worst = 0.0
for name in ["shoulder_l", "shoulder_r", "hip_l", "hip_r", "neck_base"]:
    fe, mb = col(h, r, name + "_work_fe_J"), col(h, r, name + "_work_mb_J")
    dfe = [x - fe[0] for x in fe]
    dmb = [x - mb[0] for x in mb]
    wmax = max(abs(x) for x in dfe)
    err = max(abs(a - b) for a, b in zip(dfe, dmb))
    print(f"{name}: work FE {dfe[-1]:.4f} J, multibody {dmb[-1]:.4f} J, max |W| {wmax:.3f} J, "
          f"max difference {err:.3e} J ({err / wmax:.2e})")
    assert wmax > 1.0, f"{name}: interface work {wmax} J: the pulse does not load it"
    assert err < 0.01 * wmax, f"{name}: FE and multibody interface work differ by {err / wmax:.2%}"
    worst = max(worst, err / wmax)
bal = col(h, r, "balance_error")
print(f"balance error: max |.| {max(abs(x) for x in bal):.3e}, end {bal[-1]:+.3e}; worst pairing {worst:.2e}")
assert all(math.isfinite(x) for x in bal)
assert max(abs(x) for x in bal) < 0.02, "whole-model energy balance error above 2 %"
hip = max(math.sqrt(a * a + b * b + c * c) for a, b, c in zip(col(h, r, "hip_l_fx_N"), col(h, r, "hip_l_fy_N"),
                                                           col(h, r, "hip_l_fz_N")))
assert hip > 1000, f"largest hip interface force {hip:.0f} N: the knee support does not stop the pelvis"
assert col(h, r, "fe_internal_J")[-1] > 1.0, "the FE torso does not deform"
print("run hybrid pulse: ok")
PY
}
check sled_frontal_hybrid_shared.yaml "$out/shared" --settle-time 0.05 --threads 2
check sled_frontal_hybrid.yaml "$out/sliding" --threads 1
# Bad input: an unknown organ_interfaces value is refused with file:line, exit code 2.
sed 's/organ_interfaces: shared/organ_interfaces: tied/' "$src/scenarios/hybrid/sled_frontal_hybrid_shared.yaml" > "$out/bad_oi.yaml"
set +e
msg="$("$exe" run "$out/bad_oi.yaml" --out "$out/z" 2>&1)"; rc=$?
set -e
echo "$msg"
test "$rc" -eq 2
echo "$msg" | grep -q "bad_oi.yaml:12: model: hybrid: organ_interfaces must be 'sliding' or 'shared', not 'tied'"
echo "run hybrid pulse: bad input ok"
