"""The measures and the table of bench/physical_chain.sh (which runs the tools).

physical_chain.py WORK SEEDS OPEN_LOOP_S CLOSED_LOOP_S TOOLS_MS "DESIGNS"

WORK holds runs.tsv (set, seed, design, poor fit, run folder) and, per run
folder, what the tools wrote and their exit statuses (*.rc). Each figure and
where it comes from:
  dI/dt            gmaw-metrics --json on the closed-loop log (closed-KIND.csv):
                   logs[0].didt_sc_A_per_ms, didt_arc_A_per_ms (a magnitude),
                   against +60 and -20 A/ms; the error (measured - target) /
                   |target| in %, in the arc positive for a slower fall.
  lost current     that log: the samples after the first 10 ms with u_arc at or
                   above the spec's switching threshold (the arc) and i below
                   50 A, as a share of the arc's samples; and the arc's
                   lowest current. (The closed-loop truth records the peak
                   current only, no minimum and no "current lost".)
  detection        the closed-loop truth (closed-KIND.truth.json, and
                   clean-KIND.truth.json, the run without noise):
                   results.{short_circuit,arc}.detection.delay_max_s, missed,
                   late (delay over the simulator's late_detection_s, 50 us),
                   false; the worse of the two runs, as gmaw-design's loop
                   health takes it. The truth holds no per-switch delay, so the
                   count of changes over 100 us is bounded: at least the seeds
                   whose maximum is over it, at most the late ones.
  oscillation      clean-KIND.truth.json: results.PHASE.oscillation.rms_A and
                   frequency_Hz (the true current about its least-squares line
                   over the second half of each ramp, no noise fed back), the
                   larger phase.
  E_W at limits    closed-KIND.truth.json: results.fraction_at_limits (the
                   controller's steps at E_min or E_max, the run with noise).
"""
import json
import math
import os
import sys

from run_files import log_rows, read_json, read_text

DIDT_TOLERANCE = 0.03          # of each ramp
SC_TARGET_A_PER_MS = 60.0
ARC_TARGET_A_PER_MS = -20.0
LOST_CURRENT_A = 50.0          # an arc current below this is lost
LOST_SKIP_S = 10e-3            # the start-up left out
DETECTION_MAX_S = 100e-6
OSCILLATION_MAX_A = 1.0        # spec.json loop_health.oscillation_rms_max_A's default
E_W_LIMIT_FRACTION_MAX = 0.10
PHASES = ("short_circuit", "arc")


def status(folder, name):
    """The exit status a tool left (an int, or 'skipped', or None)."""
    text = read_text(os.path.join(folder, name + ".rc"))
    if text is None:
        return None
    return int(text) if text.lstrip("-").isdigit() else text


def lost_current(log_path, threshold_V):
    """(share of the arc's samples below LOST_CURRENT_A, the arc's lowest
    current), after the first LOST_SKIP_S; (None, None) without a log."""
    arc = lost = 0
    lowest = math.inf
    try:
        f = open(log_path)
    except OSError:
        return None, None
    with f:
        for t, current, u_arc in log_rows(f, ("t_s", "i_w_A", "u_arc_V")):
            if t < LOST_SKIP_S or u_arc < threshold_V:
                continue
            arc += 1
            lost += current < LOST_CURRENT_A
            lowest = min(lowest, current)
    if arc == 0:
        return None, None
    return lost / arc, lowest


def number(value):
    return value if isinstance(value, (int, float)) and math.isfinite(value) else None


def measure(folder, kind):
    """The figures of one closed-loop run; None where a figure is missing."""
    m = {"failed": None}
    for step in ("openloop", "ident", "design-" + kind, "closed-" + kind, "clean-" + kind,
                 "metrics-" + kind):
        rc = status(folder, step)
        if rc != 0 and rc != "skipped" and m["failed"] is None:
            # The tool's last line on stderr (gmaw-design's whole output).
            lines = []
            for suffix in (".err", ".out"):
                lines += (read_text(os.path.join(folder, step + suffix)) or "").splitlines()
            m["failed"] = f"{step} exit {rc}" + (f" ({lines[-1].strip()})" if lines else "")
    model = read_json(os.path.join(folder, "model.json"))
    m["usable"] = None if model is None else model.get("verdict", {}).get("usable")
    design = read_json(os.path.join(folder, f"design-{kind}.json"))
    m["design_rc"] = status(folder, "design-" + kind)
    m["meets_spec"] = None if design is None else design.get("meets_spec")
    threshold_V = 14.4
    design_results = None
    if design is not None:
        threshold_V = design["spec"]["values"]["switching"]["u_arc_threshold_V"]
        design_results = design.get("closed_loop", {}).get("results")
    m["design_e_w"] = None if design_results is None else design_results["fraction_at_limits"]
    m["design_osc"] = None
    if design is not None and design.get("closed_loop", {}).get("noise_free_results"):
        clean = design["closed_loop"]["noise_free_results"]
        values = [number(clean[p]["oscillation"]["rms_A"]) for p in PHASES]
        m["design_osc"] = max((v for v in values if v is not None), default=None)

    metrics = read_json(os.path.join(folder, f"metrics-{kind}.json"))
    m["sc_err"] = m["arc_err"] = None
    if metrics is not None:
        log = metrics["logs"][0]
        sc, arc = number(log["didt_sc_A_per_ms"]), number(log["didt_arc_A_per_ms"])
        if sc is not None:
            m["sc_err"] = 100 * (sc - SC_TARGET_A_PER_MS) / abs(SC_TARGET_A_PER_MS)
        if arc is not None:
            m["arc_err"] = 100 * (-arc - ARC_TARGET_A_PER_MS) / abs(ARC_TARGET_A_PER_MS)
    m["lost"], m["min_arc"] = lost_current(os.path.join(folder, f"closed-{kind}.csv"), threshold_V)

    noisy = read_json(os.path.join(folder, f"closed-{kind}.truth.json"))
    clean = read_json(os.path.join(folder, f"clean-{kind}.truth.json"))
    runs = [r["results"] for r in (noisy, clean) if r is not None]
    m["det_max"] = m["det_noisy"] = m["det_clean"] = None
    m["missed"] = m["late"] = m["false"] = None
    if len(runs) == 2:
        delays = [number(r[p]["detection"]["delay_max_s"]) for r in runs for p in PHASES]
        delays = [d for d in delays if d is not None]
        m["det_max"] = max(delays) if delays else None
        for label, r in zip(("det_noisy", "det_clean"), runs):
            values = [number(r[p]["detection"]["delay_max_s"]) for p in PHASES]
            m[label] = max((v for v in values if v is not None), default=None)
        m["missed"] = max(sum(r[p]["detection"]["missed"] for p in PHASES) for r in runs)
        m["late"] = max(sum(r[p]["detection"]["late"] for p in PHASES) for r in runs)
        m["false"] = max(sum(r[p]["detection"]["false"] for p in PHASES) for r in runs)
    m["osc"] = m["osc_Hz"] = m["osc_noisy"] = None
    if clean is not None:
        pairs = [(number(clean["results"][p]["oscillation"]["rms_A"]),
                  number(clean["results"][p]["oscillation"]["frequency_Hz"])) for p in PHASES]
        pairs = [pair for pair in pairs if pair[0] is not None]
        if pairs:
            m["osc"], m["osc_Hz"] = max(pairs)
    m["e_w"] = m["true_sc"] = m["true_arc"] = m["peak"] = m["cycles"] = None
    if noisy is not None:
        r = noisy["results"]
        m["e_w"] = r["fraction_at_limits"]
        m["true_sc"] = number(r["short_circuit"]["true_didt_error"])
        m["true_arc"] = number(r["arc"]["true_didt_error"])
        m["peak"] = r["peak_current_A"]
        m["cycles"] = r["cycles"]
        values = [number(r[p]["oscillation"]["rms_A"]) for p in PHASES]
        m["osc_noisy"] = max((v for v in values if v is not None), default=None)

    m["pass_didt"] = (m["sc_err"] is not None and m["arc_err"] is not None
                      and abs(m["sc_err"]) <= 100 * DIDT_TOLERANCE
                      and abs(m["arc_err"]) <= 100 * DIDT_TOLERANCE)
    m["pass_current"] = m["lost"] is not None and m["lost"] == 0
    m["pass_detect"] = (m["det_max"] is not None and m["det_max"] <= DETECTION_MAX_S
                        and m["missed"] == 0)
    m["pass_osc"] = m["osc"] is not None and m["osc"] <= OSCILLATION_MAX_A
    m["pass_e_w"] = m["e_w"] is not None and m["e_w"] < E_W_LIMIT_FRACTION_MAX
    return m


def worst_abs(values):
    values = [v for v in values if v is not None]
    return max(values, key=abs) if values else None


def worst_max(values):
    values = [v for v in values if v is not None]
    return max(values) if values else None


def worst_min(values):
    values = [v for v in values if v is not None]
    return min(values) if values else None


def fmt(value, spec, scale=1, unit=""):
    return "n/a" if value is None else format(value * scale, spec) + unit


def main():
    work, seeds, open_s, closed_s, tools_ms, designs = sys.argv[1:]
    seeds = int(seeds)
    runs = {}
    order = []
    with open(os.path.join(work, "runs.tsv")) as f:
        for line in f:
            name, seed, kind, poor, folder = line.rstrip("\n").split("\t")
            key = (name, kind)
            if key not in runs:
                runs[key] = []
                order.append(key)
            m = measure(folder, kind)
            m["seed"], m["poor"] = int(seed), poor == "1"
            runs[key].append(m)

    print(f"The chain on the physical process: {seeds} seeds, open loop {open_s} s, "
          f"closed loop {closed_s} s")
    print()
    for name in dict.fromkeys(name for name, _ in order):
        base, _, variant = name.partition("+")
        description = json.load(open(os.path.join(work, base + ".json"))).get("description", "")
        if variant:
            description += (" Designed with its converter's lag (30, 50, 70 us) among the "
                            "spec's scenarios.")
        print(f"- `{name}`: {description}")
    if "robust" not in designs.split():
        print("- robust: not available in this build")
    print()
    print("Worst over the seeds; pass counts against: dI/dt within 3 % of +60 and -20 A/ms "
          "(gmaw-metrics on the closed-loop log), no arc sample under 50 A after 10 ms, every "
          "phase change detected within 100 us and none missed, oscillation at most 1 A rms "
          "(noise-free run), E_W at its limits under 10 % of the steps. Detection: the largest "
          "delay in the run with noise / in the run without (the worse counts); \"> 100 us\" "
          "is the count of phase changes detected later than 100 us, over the seeds, as far "
          "as the truth bounds it (it records the maximum and the count over 50 us, not each "
          "delay).")
    print()
    print("| set | design | poor fit | meets_spec | dI/dt sc | dI/dt arc | min arc I "
          "| arc < 50 A | detect max (noise / none) | > 100 us | missed | oscillation | E_W at limits "
          "| pass dI/dt | pass current | pass detect | pass osc | pass E_W |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    failures = []
    for key in order:
        name, kind = key
        ms = runs[key]
        n = len(ms)
        for m in ms:
            if m["failed"]:
                failures.append(f"{name}/{kind} seed {m['seed']}: {m['failed']}")
        poor = sum(m["poor"] for m in ms)
        meets = sum(m["meets_spec"] is True for m in ms)
        rcs = sorted({str(m["design_rc"]) for m in ms})
        over = sum(m["det_max"] is not None and m["det_max"] > DETECTION_MAX_S for m in ms)
        late = sum(m["late"] or 0 for m in ms)
        over_text = ("n/a" if all(m["det_max"] is None for m in ms)
                     else "0" if over == 0 else f">= {over}, <= {late}")
        worst_osc = max((m for m in ms if m["osc"] is not None), key=lambda m: m["osc"],
                        default=None)
        osc_text = "n/a" if worst_osc is None else (
            f"{worst_osc['osc']:.2f} A" +
            (f" at {worst_osc['osc_Hz'] / 1e3:.1f} kHz"
             if worst_osc["osc_Hz"] is not None and worst_osc["osc"] >= 0.1 else ""))
        cells = [
            name, kind, f"{poor}/{n}", f"{meets}/{n} (exit {','.join(rcs)})",
            fmt(worst_abs([m["sc_err"] for m in ms]), "+.2f", unit=" %"),
            fmt(worst_abs([m["arc_err"] for m in ms]), "+.2f", unit=" %"),
            fmt(worst_min([m["min_arc"] for m in ms]), ".1f", unit=" A"),
            fmt(worst_max([m["lost"] for m in ms]), ".2f", 100, unit=" %"),
            fmt(worst_max([m["det_noisy"] for m in ms]), ".1f", 1e6) + " / "
            + fmt(worst_max([m["det_clean"] for m in ms]), ".1f", 1e6, unit=" us"),
            over_text,
            fmt(worst_max([m["missed"] for m in ms]), "d"),
            osc_text,
            fmt(worst_max([m["e_w"] for m in ms]), ".1f", 100, unit=" %"),
        ] + [f"{sum(m[p] for m in ms)}/{n}"
             for p in ("pass_didt", "pass_current", "pass_detect", "pass_osc", "pass_e_w")]
        print("| " + " | ".join(cells) + " |")
    print()
    print("Beside it, the worst over the seeds of: the dI/dt error of the true current "
          "(closed-loop truth, results.PHASE.true_didt_error: the plant's current, the "
          "current sensor's gain error not in it), the oscillation with the noise fed back "
          "(the run with noise), what the design predicted on its identified circuit "
          "(design.json closed_loop: E_W at limits, oscillation without noise), the peak "
          "current, the detector's late (> 50 us) and false phase changes summed over the seeds.")
    print()
    print("| set | design | true dI/dt sc | true dI/dt arc | oscillation with noise "
          "| design's E_W at limits | design's oscillation | peak current | late > 50 us "
          "| false | fewest cycles |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for key in order:
        name, kind = key
        ms = runs[key]
        cells = [
            name, kind,
            fmt(worst_abs([m["true_sc"] for m in ms]), "+.2f", 100, unit=" %"),
            fmt(worst_abs([m["true_arc"] for m in ms]), "+.2f", 100, unit=" %"),
            fmt(worst_max([m["osc_noisy"] for m in ms]), ".2f", unit=" A"),
            fmt(worst_max([m["design_e_w"] for m in ms]), ".1f", 100, unit=" %"),
            fmt(worst_max([m["design_osc"] for m in ms]), ".3f", unit=" A"),
            fmt(worst_max([m["peak"] for m in ms]), ".0f", unit=" A"),
            str(sum(m["late"] or 0 for m in ms)),
            str(sum(m["false"] or 0 for m in ms)),
            fmt(worst_min([m["cycles"] for m in ms]), "d"),
        ]
        print("| " + " | ".join(cells) + " |")
    print()
    if failures:
        print("Runs that did not complete (the step that failed, its exit status and last line): "
              + "; ".join(failures))
    else:
        print("Every run completed (each tool exit 0).")
    print(f"tools: {int(tools_ms) / 1000:.1f} s")


if __name__ == "__main__":
    main()
