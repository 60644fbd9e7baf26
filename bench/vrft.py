"""bench/vrft.sh's consistency figure: the arc's VRFT theta over the seeds
against the ideal PI of the reference model each design took (vrft.sh
says how)."""
import json
import math
import statistics
import sys

model_path, work, seeds = sys.argv[1], sys.argv[2], int(sys.argv[3])
model = json.load(open(model_path))
L = model["known"]["L_H"]
R = model["known"]["RL_ohm"] + model["arc"]["parameters"]["R_arc_ohm"]
T = 1e-5
p = math.exp(-R * T / L)
b = (1 - p) / R
iv, ls, bi = [], [], []
for s in range(1, seeds + 1):
    d = json.load(open(f"{work}/v{s}.json"))["vrft"]["arc"]
    ref = d["reference_model"]
    if ref["kind"] == "slow pole":
        kp, ki = ref["n0"] * ref["z_c"] / b, ref["n0"] * (1 - ref["z_c"]) / b
    else:
        kp, ki = ref["b0"] * p / b, ref["b0"] * (1 - p) / b
    iv.append(d["theta_instrumental_variables"][0] / kp)
    bi.append(d["theta_instrumental_variables"][1] / ki)
    ls.append(d["theta_least_squares"][0] / kp)
def line(name, values):
    worst = max(abs(v - 1) for v in values)
    print(f"{name}: mean {statistics.mean(values):.4f}, sd {statistics.pstdev(values):.4f}, "
          f"worst |ratio - 1| {worst * 100:.2f} %, within 2 %: "
          f"{sum(abs(v - 1) <= 0.02 for v in values)} of {len(values)}")
line("arc Kp / Kp*  (instrumental variables)", iv)
line("arc b_i / b_i* (instrumental variables)", bi)
line("arc Kp / Kp*  (least squares)", ls)
