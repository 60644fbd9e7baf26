"""The Cramer-Rao bound of the arc's Kp on excited logs (bench/vrft.sh).

vrft_crb.py MODEL.json SPEC.json LOG.csv...

For the paper's arc the ideal PI of either reference is Kp* = n0 z_c / b
(or b0 p / b), so Kp's relative error is b's: the bound on b's relative
standard deviation is the bound on Kp's. The arc, sampled at the control
rate T, is x(k+1) = p x(k) + b E_W(k) + c_s in each arc segment s (from
one switch, u_arc crossing the spec's threshold, to the next), with
p = exp(-R T / L), b = (1 - p) / R, R = R_L + R_arc, and the log's current
i = x + v, v white: the noise's sd and the ADC's step (1 A: var 1/12).
Unknowns: b, p, and each segment's initial current and constant (the
output-error fit's). The Fisher information of (b, p) is the sum over
segments of the Schur complement of the segment's (x0, c_s) block in
J^T J / sigma^2, J the sensitivities of x; the bound is its inverse.
Printed: the bound on sd(b) / b over all the logs together.
"""
import json
import math
import sys

from run_files import log_rows

model_path, spec_path, logs = sys.argv[1], sys.argv[2], sys.argv[3:]
model = json.load(open(model_path))
spec = json.load(open(spec_path))
L = model["known"]["L_H"]
R = model["known"]["RL_ohm"] + model["arc"]["parameters"]["R_arc_ohm"]
T = 1.0 / spec["control_rate_Hz"]
threshold = spec["switching"]["u_arc_threshold_V"]
p = math.exp(-R * T / L)
b = (1 - p) / R
NOISE_SD_A = 3.0
sigma2 = NOISE_SD_A ** 2 + 1.0 / 12.0

info = [[0.0, 0.0], [0.0, 0.0]]
segments = rows = 0
for path in logs:
    with open(path) as f:
        e_w, u_arc = (list(c) for c in zip(*log_rows(f, ("e_w_V", "u_arc_V"))))
    arc = [v >= threshold for v in u_arc]
    k = 0
    while k < len(arc):
        if not arc[k]:
            k += 1
            continue
        start = k
        while k < len(arc) and arc[k]:
            k += 1
        if k - start < 8:
            continue
        # Sensitivities of x to (b, p, x0, c) along the segment.
        x = s_b = s_p = s_c = 0.0
        s_x0 = 1.0
        G = [[0.0] * 4 for _ in range(4)]
        for j in range(start, k):
            v = (s_b, s_p, s_x0, s_c)
            for r in range(4):
                for c in range(4):
                    G[r][c] += v[r] * v[c]
            s_p_next = p * s_p + x
            s_b = p * s_b + e_w[j]
            x = p * x + b * e_w[j]
            s_p = s_p_next
            s_x0 *= p
            s_c = p * s_c + 1.0
        det = G[2][2] * G[3][3] - G[2][3] * G[3][2]
        inv = [[G[3][3] / det, -G[2][3] / det], [-G[3][2] / det, G[2][2] / det]]
        for r in range(2):
            for c in range(2):
                info[r][c] += G[r][c] - sum(G[r][2 + m] * inv[m][n] * G[c][2 + n]
                                            for m in range(2) for n in range(2))
        segments += 1
        rows += k - start
det = info[0][0] * info[1][1] - info[0][1] ** 2
sd_b = math.sqrt(sigma2 * info[1][1] / det)
print(f"Cramer-Rao bound on sd(Kp) / Kp = sd(b) / b: {100 * sd_b / b:.3f} % "
      f"({len(logs)} logs, {segments} arc segments, {rows} samples, {NOISE_SD_A} A of noise)")
