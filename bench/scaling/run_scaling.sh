#!/usr/bin/env bash
# Wall times and speed-ups of simtune's parallel paths on this machine:
#   - the robustness suite (models/suites/grab_and_go_robustness.yaml: 30 cases) with the paper
#     study's two controller sets, on 1 thread, on 2 threads, and on 2 MPI ranks (mpirun -np 2);
#   - the paper study (bench/specs/paper.yaml) with GP-EI proposing q = 1 and q = 2 points per
#     batch (the optimizer's `batch:` key).
# Every configuration must give the same bench results (checked); q = 2 is a different algorithm,
# so only its cost is reported beside q = 1's.
#
# Usage: bench/scaling/run_scaling.sh [BUILD_DIR [OUT_DIR]]
#   BUILD_DIR  a build with the simtune binary and its plugins (default build/release)
#   OUT_DIR    where runs and the table go (default out/scaling); the table is OUT_DIR/scaling.md
#   QUICK=1    a smoke run: 12 suite cases (2 payloads) and 8 evaluations per joint
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
build="$(cd "${1:-$root/build/release}" && pwd)"
out="${2:-$root/out/scaling}"
simtune="$build/bin/simtune"
[[ -x "$simtune" ]] || { echo "error: $simtune not found; build the simtune target first" >&2; exit 2; }
command -v mpirun > /dev/null || { echo "error: mpirun not found (apt-get install openmpi-bin)" >&2; exit 2; }
# CI and this machine run as root, which Open MPI refuses unless told.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$out/specs"
rm -rf "$out"/paper-q* "$out"/bench-*

evaluations=20
# Copies of the spec and suite with absolute model paths, so they run from out/.
sed -e "s#\.\./\.\./models#$root/models#g" "$root/bench/specs/paper.yaml" > "$out/specs/paper-q1.yaml"
suite_src="$root/models/suites/grab_and_go_robustness.yaml"
sed -e "s#\.\./robots#$root/models/robots#g; s#\.\./scenarios#$root/models/scenarios#g" \
  "$suite_src" > "$out/specs/robustness.yaml"
if [[ "${QUICK:-0}" == 1 ]]; then
  evaluations=8
  sed -i -e "s#evaluations: 20#evaluations: $evaluations#" "$out/specs/paper-q1.yaml"
  sed -i -e "s#payload.mass: \[.*\]#payload.mass: [0.0, 3.5]#" "$out/specs/robustness.yaml"
fi
sed -e "s#\(optimizer: {plugin: gp_ei[^}]*\)}#\1, batch: 2}#" \
  "$out/specs/paper-q1.yaml" > "$out/specs/paper-q2.yaml"
grep -q "batch: 2" "$out/specs/paper-q2.yaml" || { echo "error: could not set batch: 2" >&2; exit 1; }

declare -A wall
timed() {  # timed NAME COMMAND...: runs it, logs to OUT/NAME.log, records the wall time
  local name="$1"; shift
  local t0 t1
  echo "== $name: $*" >&2
  t0=$(date +%s.%N)
  "$@" > "$out/$name.log" 2>&1 || echo "   (exit code $?; see $out/$name.log)" >&2
  t1=$(date +%s.%N)
  wall[$name]=$(python3 -c "print(f'{$t1 - $t0:.1f}')")
  echo "   ${wall[$name]} s" >&2
}

load_before=$(cut -d' ' -f1-3 /proc/loadavg)
timed paper-q1 "$simtune" run "$out/specs/paper-q1.yaml" --out "$out/paper-q1" --jobs 2 --no-traces
timed paper-q2 "$simtune" run "$out/specs/paper-q2.yaml" --out "$out/paper-q2" --jobs 2 --no-traces
bench=(bench "$out/specs/robustness.yaml" --controllers "$out/paper-q1" --json)
timed bench-jobs1 "$simtune" "${bench[@]}" --jobs 1 --out "$out/bench-jobs1"
timed bench-jobs2 "$simtune" "${bench[@]}" --jobs 2 --out "$out/bench-jobs2"
timed bench-mpi2 mpirun --oversubscribe -np 2 "$simtune" "${bench[@]}" --jobs 1 --out "$out/bench-mpi2"
load_after=$(cut -d' ' -f1-3 /proc/loadavg)

python3 - "$out" "$load_before" "$load_after" "$evaluations" \
  "${wall[paper-q1]}" "${wall[paper-q2]}" "${wall[bench-jobs1]}" "${wall[bench-jobs2]}" \
  "${wall[bench-mpi2]}" <<'PY' | tee "$out/scaling.md"
import json, os, sys
out, load0, load1, evals = sys.argv[1:5]
q1, q2, j1, j2, m2 = map(float, sys.argv[5:10])

def summary(name):
    try:
        with open(os.path.join(out, name, "summary.json")) as f:
            return json.load(f)
    except OSError:
        return None

def results(name):
    s = summary(name)
    return None if s is None else [(r["case"], r["controller_set"], r["seed_index"], r["ok"],
                                    r["cost"], r["reason"]) for r in s["results"]]

def best(name):
    s = summary(name)
    if s is None:
        return "-"
    tuned = s.get("compare", {}).get("tuned", {})
    return f"{tuned['cost']:.6g}" if tuned.get("cost") is not None else "-"

def trials(name):
    s = summary(name)
    return s["trials"] if s else 0

base = results("bench-jobs1")
def same(name):
    r = results(name)
    return "yes" if r is not None and r == base else "NO"

print(f"Machine: {os.cpu_count()} cores; load average before {load0}, after {load1}.\n")
print("| workload | configuration | trials | wall [s] | speed-up | results |")
print("|---|---|---:|---:|---:|---|")
n = trials("bench-jobs1")
print(f"| robustness suite | 1 thread (`--jobs 1`) | {n} | {j1:.1f} | 1.00 | reference |")
print(f"| robustness suite | 2 threads (`--jobs 2`) | {trials('bench-jobs2')} | {j2:.1f} | "
      f"{j1 / j2:.2f} | identical: {same('bench-jobs2')} |")
print(f"| robustness suite | 2 MPI ranks (`mpirun -np 2`) | {trials('bench-mpi2')} | {m2:.1f} | "
      f"{j1 / m2:.2f} | identical: {same('bench-mpi2')} |")
print(f"| paper study ({evals} evaluations per joint) | GP-EI q = 1, `--jobs 2` | "
      f"{trials('paper-q1')} | {q1:.1f} | 1.00 | tuned J = {best('paper-q1')} |")
print(f"| paper study ({evals} evaluations per joint) | GP-EI q = 2, `--jobs 2` | "
      f"{trials('paper-q2')} | {q2:.1f} | {q1 / q2:.2f} | tuned J = {best('paper-q2')} |")
PY
