"""bench/vrft.sh's consistency figure: the arc's VRFT theta over the seeds
against the ideal PI of the reference model each design took (vrft.sh
says how)."""
import json
import math
import statistics
import sys

model_path, work, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
first = int(sys.argv[4]) if len(sys.argv) > 4 else 1
model = json.load(open(model_path))
L = model["known"]["L_H"]
R = model["known"]["RL_ohm"] + model["arc"]["parameters"]["R_arc_ohm"]
T = 1e-5
p = math.exp(-R * T / L)
b = (1 - p) / R
designed, designed_bi, iv, ls, bi, basic, basic_bi = [], [], [], [], [], [], []
refined = 0
for s in range(first, first + seeds):
    d = json.load(open(f"{work}/v{s}.json"))["vrft"]["arc"]
    ref = d["reference_model"]
    if ref["kind"] == "slow pole":
        kp, ki = ref["n0"] * ref["z_c"] / b, ref["n0"] * (1 - ref["z_c"]) / b
    else:
        kp, ki = ref["b0"] * p / b, ref["b0"] * (1 - p) / b
    designed.append(d["theta"][0] / kp)
    designed_bi.append(d["theta"][1] / ki)
    iv.append(d["theta_instrumental_variables"][0] / kp)
    bi.append(d["theta_instrumental_variables"][1] / ki)
    ls.append(d["theta_least_squares"][0] / kp)
    if "theta_basic_instrumental_variables" in d:
        basic.append(d["theta_basic_instrumental_variables"][0] / kp)
        basic_bi.append(d["theta_basic_instrumental_variables"][1] / ki)
        refined += d["instrumental_refinement"] == "refined"
def line(name, values):
    worst = max(abs(v - 1) for v in values)
    print(f"{name}: mean {statistics.mean(values):.4f}, sd {statistics.pstdev(values):.4f}, "
          f"worst |ratio - 1| {worst * 100:.2f} %, within 2 %: "
          f"{sum(abs(v - 1) <= 0.02 for v in values)} of {len(values)}")
estimator = json.load(open(f"{work}/v{first}.json"))["vrft"]["arc"]["estimator"]
line(f"arc Kp / Kp*  (as designed: {estimator})", designed)
line(f"arc b_i / b_i* (as designed: {estimator})", designed_bi)
line("arc Kp / Kp*  (instrumental variables)", iv)
line("arc b_i / b_i* (instrumental variables)", bi)
if basic:
    line("arc Kp / Kp*  (basic instrumental variables)", basic)
    line("arc b_i / b_i* (basic instrumental variables)", basic_bi)
    print(f"refined estimate taken in {refined} of {len(iv)}")
line("arc Kp / Kp*  (least squares)", ls)
