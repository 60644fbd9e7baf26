#!/usr/bin/env bash
# compare_ident.sh [BUILD_DIR]
#
# gmaw-ident beside the same fit written with SciPy (bench/scipy_ident.py:
# least_squares, closed-form segments, sparse finite-difference Jacobian),
# in the same run, on the same 2-s, 100-kHz log of the paper's circuit
# (identification_bench --write-log: gmaw-sim's process, seed 1). Timed
# by CPU time (user + system), so that other work on the machine does not
# tilt the ratio, with the wall-clock times beside:
# - SciPy in its process, from reading the CSV to both fitted phases
#   (best of 3);
# - gmaw in its process likewise (identification_bench's
#   BM_IdentifyFromCsv, median of 5): the like-for-like figure;
# - the whole gmaw-ident process (best of 5), which adds loading the
#   shared libraries, the digest of the log and writing model.json. SciPy starts
# from gmaw-ident's equation-error start (model.json's solver.start) and
# stops by the same rule, so both solve the same problem to the same
# precision; their parameters and sums of squares are printed side by side.
# BUILD_DIR (default build/release) holds apps/gmaw-ident and
# bench/identification_bench.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$root/build/release}
python=/usr/bin/python3  # Debian's, with python3-scipy and python3-numpy
ident=$build/apps/gmaw-ident
bench=$build/bench/identification_bench
source "$root/bench/require_built.sh"
require_built compare_ident.sh "$build" "$ident" "$bench"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log=$work/openloop-2s-100kHz.csv
known=L_H=1.8e-4,RL_ohm=0.016

"$bench" --write-log="$log"

# gmaw-ident: best of 5 by CPU time (the children's rusage around each run).
"$python" - "$ident" "$log" "$known" "$work/model.json" >"$work/gmaw.txt" <<'EOF'
import resource, subprocess, sys, time
ident, log, known, model = sys.argv[1:]
best_cpu = best_wall = float("inf")
for _ in range(5):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([ident, log, "--known", known, "-o", model, "--quiet"], check=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    best_cpu, best_wall = min(best_cpu, cpu), min(best_wall, wall)
print(best_cpu, best_wall)
EOF
read -r gmaw_cpu gmaw_wall <"$work/gmaw.txt"

"$bench" --benchmark_filter='^BM_IdentifyFromCsv$' --benchmark_repetitions=5 \
  --benchmark_report_aggregates_only=true --benchmark_format=json >"$work/bench.json"

"$python" "$root/bench/scipy_ident.py" "$log" --known "$known" --start "$work/model.json" \
  --repeats 3 >"$work/scipy.json"

"$python" - "$work/model.json" "$work/scipy.json" "$gmaw_cpu" "$gmaw_wall" "$(stat -c %s "$log")" \
  "$work/bench.json" <<'EOF'
import json, sys
model, scipy = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
gmaw_cpu, gmaw_wall, size = float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5])
median = next(r for r in json.load(open(sys.argv[6]))["benchmarks"]
              if r.get("aggregate_name") == "median")
scale = {"ns": 1e-9, "us": 1e-6, "ms": 1e-3, "s": 1.0}[median["time_unit"]]
bench_cpu, bench_wall = median["cpu_time"] * scale, median["real_time"] * scale
print(f"log: {model['sources'][0]['samples']} samples at {model['sources'][0]['rate_Hz'] / 1e3:g} kHz, "
      f"{size / 1e6:.1f} MB; {model['short_circuit']['fit']['segments']} short circuits, "
      f"{model['arc']['fit']['segments']} arcs")
names = {"short_circuit": ["R1_ohm", "R2_ohm", "C_F"], "arc": ["R_arc_ohm", "E_ac_V"]}
for phase, keys in names.items():
    ours = model[phase]
    theirs = scipy[phase]
    print(f"{phase}:")
    for key, value in zip(keys, theirs["parameters"]):
        print(f"  {key:10s} gmaw-ident {ours['parameters'][key]:<12.6g} SciPy {value:<12.6g}")
    print(f"  sum of squares: gmaw-ident {2 * ours['solver']['final_cost']:.6f} "
          f"({ours['solver']['iterations']} iterations), SciPy {theirs['sum_of_squares']:.6f} "
          f"({theirs['function_evaluations']} evaluations, {theirs['status']})")
print(f"SciPy least_squares, CSV read to both phases: {scipy['cpu_s'] * 1e3:7.1f} ms CPU "
      f"{scipy['wall_s'] * 1e3:7.1f} ms wall")
print(f"gmaw, CSV read to both phases (in process):   {bench_cpu * 1e3:7.1f} ms CPU "
      f"{bench_wall * 1e3:7.1f} ms wall   ratio {scipy['cpu_s'] / bench_cpu:.1f} x")
print(f"gmaw-ident, the whole process:                {gmaw_cpu * 1e3:7.1f} ms CPU "
      f"{gmaw_wall * 1e3:7.1f} ms wall   ratio {scipy['cpu_s'] / gmaw_cpu:.1f} x")
print("ratios by CPU time, SciPy / gmaw (the issue's target: 30 x)")
EOF
