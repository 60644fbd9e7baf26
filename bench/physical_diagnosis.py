"""The measures and the tables of bench/physical_diagnosis.sh (which runs the tools).

physical_diagnosis.py WORK SEEDS DURATION_S RATE_HZ

WORK holds runs.tsv (case, seed, run folder: neck, arc-length, inverter-lag,
baseline, baseline-cable (the baseline's logs, the cable inside --known),
circuit-paper-prbs, circuit-test); each run folder the log's and
the fit's exit statuses (sim.rc, ident.rc), whether the fit was refused and
taken again with --accept-poor-fit (poor) and model.json. WORK/speed holds
the speed runs' times.tsv (per run, by bash's time: wall, user and system
s; then by /usr/bin/time, or "- - -" without it), gmaw-ident's flags and
load (the cores, the 1-min load average before and after the runs).

The rules are those of tests/ident/identification_diagnosis_test.cc, on
model.json's keys (PHASE is short_circuit or arc):
  neck          short_circuit.diagnosis.time_in_phase.growing and a sentence
                of short_circuit.warnings containing "towards the end of the
                short circuit", or .drift and one containing "(a neck?)"
                (the test's Warns: a substring);
  arc length    arc.diagnosis.spectrum.low_frequency_misfit and a sentence of
                arc.warnings containing "at low frequency";
  inverter lag  (short_circuit.diagnosis.delay.significant or
                arc.diagnosis.delay.significant) and a sentence of
                arc.warnings or short_circuit.warnings containing "the
                current follows E_W" (the delay's own sentence);
  any finding   (AnyFinding, the silence test's) in either phase:
                spectrum.low_frequency_misfit, spectrum.high_frequency_misfit,
                time_in_phase.drift, time_in_phase.growing, delay.significant.
"""
import statistics
import sys

from run_files import read_json, read_text

KINDS = (("neck", "neck"), ("arc-length", "arc length"), ("inverter-lag", "inverter lag"))
REQUIRED = 4          # of 5: the test's kRequiredDetections
SPEED_TARGET_S = 0.1


def warns(phase, words):
    return any(words in w for w in phase.get("warnings", []))


def named_neck(m):
    sc = m["short_circuit"]
    t = sc["diagnosis"]["time_in_phase"]
    return ((t["growing"] and warns(sc, "towards the end of the short circuit")) or
            (t["drift"] and warns(sc, "(a neck?)")))


def named_arc_length(m):
    arc = m["arc"]
    return arc["diagnosis"]["spectrum"]["low_frequency_misfit"] and warns(arc, "at low frequency")


def named_inverter_lag(m):
    sc, arc = m["short_circuit"], m["arc"]
    significant = sc["diagnosis"]["delay"]["significant"] or arc["diagnosis"]["delay"]["significant"]
    return significant and delay_sentence(m)


def delay_sentence(m):
    # The delay's own sentence ("the current follows E_W N samples late").
    return (warns(m["short_circuit"], "the current follows E_W") or
            warns(m["arc"], "the current follows E_W"))


RULES = {"neck": named_neck, "arc-length": named_arc_length, "inverter-lag": named_inverter_lag}
NAMES = dict(KINDS)


def findings(m):
    """The findings of each phase, in short words: 'sc: low f, growing'."""
    parts = []
    for key, short in (("short_circuit", "sc"), ("arc", "arc")):
        d = m[key]["diagnosis"]
        words = []
        if d["spectrum"]["low_frequency_misfit"]:
            words.append("low f")
        if d["spectrum"]["high_frequency_misfit"]:
            words.append(f"peak {d['spectrum']['peak_frequency_Hz'] / 1e3:.3g} kHz")
        if d["time_in_phase"]["drift"]:
            words.append("drift")
        if d["time_in_phase"]["growing"]:
            words.append("growing")
        if d["delay"]["significant"]:
            words.append(f"delay {d['delay']['best_samples']}")
        if words:
            parts.append(f"{short}: {', '.join(words)}")
    return "; ".join(parts) if parts else "none"


def any_finding(m):
    return findings(m) != "none"


def load(work):
    runs = {}
    with open(f"{work}/runs.tsv") as f:
        for line in f:
            case, seed, folder = line.rstrip("\n").split("\t")
            sim_rc = read_text(f"{folder}/sim.rc")
            ident_rc = read_text(f"{folder}/ident.rc")
            model = read_json(f"{folder}/model.json") if ident_rc == "0" else None
            failure = None
            if sim_rc != "0":
                failure = f"gmaw-sim exit {sim_rc}"
            elif model is None:
                failure = f"gmaw-ident exit {ident_rc}"
            runs.setdefault(case, []).append({
                "seed": int(seed), "model": model, "failure": failure,
                "poor": read_text(f"{folder}/poor") == "1", "what": read_text(f"{folder}/what")})
    return runs


def named_kinds(m):
    return [case for case, _ in KINDS if RULES[case](m)]


def main():
    work, seeds, duration_s, rate_Hz = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
    runs = load(work)
    target = REQUIRED if seeds == 5 else -(-REQUIRED * seeds // 5)

    print(f"Single-effect physical logs: {duration_s} s at {rate_Hz / 1e3:g} kHz, PRBS E_W "
          f"(21.1 V +/- 2 V, 20 Hz to 5 kHz), seeds 1 to {seeds}; every effect off but the "
          f"droplets' transfer and the kind's; the right kind named by the rule of "
          f"tests/ident/identification_diagnosis_test.cc.")
    print()
    print("| effect kind | effects on | named right | target | poor fits accepted | "
          "also named | findings (seeds) | named instead when wrong (seed: kinds named; findings) |")
    print("|---|---|---|---|---|---|---|---|")
    effects_on = {"neck": "neck", "arc-length": "arc_voltage_length, stickout_resistance",
                  "inverter-lag": "inverter_lag, pwm_delay"}
    for case, name in KINDS:
        right, poor, wrong, also, seen = 0, 0, [], {}, {}
        for r in runs.get(case, []):
            poor += r["poor"]
            m = r["model"]
            if m is None:
                wrong.append(f"{r['seed']}: {r['failure']}")
                continue
            kinds = named_kinds(m)
            seen[findings(m)] = seen.get(findings(m), 0) + 1
            if case in kinds:
                right += 1
            else:
                others = ", ".join(NAMES[k] for k in kinds) or "nothing"
                wrong.append(f"{r['seed']}: {others}; {findings(m)}")
            for k in kinds:
                if k != case:
                    also[k] = also.get(k, 0) + 1
        verdict = "yes" if right >= target else "**no**"
        also_text = ", ".join(f"{NAMES[k]} in {n}" for k, n in also.items()) or "-"
        print(f"| {name} | {effects_on[case]} | {right} of {seeds} | >= {target}: {verdict} | "
              f"{poor} | {also_text} | {'<br>'.join(f'{k} ({n})' for k, n in seen.items()) or '-'} | "
              f"{'<br>'.join(wrong) or '-'} |")

    print()
    print("False alarms: logs with no effect of the three kinds.")
    print()
    print("| logs | kind named (false alarm) | any finding (the silence test's rule) | "
          "poor fits accepted | where (seed: kinds named; findings) |")
    print("|---|---|---|---|---|")
    alarm_cases = (
        ("circuit-paper-prbs", f"the paper's circuit (gmaw-sim --model data/model-paper.json), "
                               f"PRBS E_W, seeds 1 to {seeds}"),
        ("circuit-test", "the silence test's: seed 40 + s, PRBS for odd s, constant for even, "
                         "the paper's circuit for s <= 3, the fast capacitor after"),
        ("baseline", "physical, every effect off but the droplets' transfer, PRBS (not the "
                     "circuit: the cable outside --known)"),
        ("baseline-cable", "the same logs, the cable inside --known (L + L_c, R_L + R_c)"),
    )
    for case, description in alarm_cases:
        alarms, findings_count, poor, where = 0, 0, 0, []
        rs = runs.get(case, [])
        for r in rs:
            poor += r["poor"]
            m = r["model"]
            if m is None:
                where.append(f"{r['seed']}: {r['failure']}")
                continue
            kinds = named_kinds(m)
            alarms += bool(kinds)
            findings_count += any_finding(m)
            if kinds or any_finding(m):
                label = f" ({r['what']})" if r["what"] else ""
                where.append(f"{r['seed']}{label}: {', '.join(NAMES[k] for k in kinds) or 'nothing'}; "
                             f"{findings(m)}")
        print(f"| {description} | {alarms} of {len(rs)} | {findings_count} of {len(rs)} | {poor} | "
              f"{'<br>'.join(where) or '-'} |")

    speed = f"{work}/speed"
    bash_rows, gnu_rows = [], []
    with open(f"{speed}/times.tsv") as f:
        for line in f:
            fields = line.split()
            bash_rows.append((float(fields[0]), float(fields[1]) + float(fields[2])))
            if len(fields) == 6 and "-" not in fields[3:]:
                gnu_rows.append((float(fields[3]), float(fields[4]) + float(fields[5])))
    flags = read_text(f"{speed}/flags")
    machine = (read_text(f"{speed}/load") or "").split()
    load_text = (f"; {machine[0]} cores, 1-min load average {machine[1]} before the runs and "
                 f"{machine[2]} after" if len(machine) == 3 else "")
    model = read_json(f"{speed}/model.json") or {}
    sources = model.get("sources") or [{}]
    usable = {True: "yes", False: "no"}.get((model.get("verdict") or {}).get("usable"), "?")
    print()
    print(f"gmaw-ident's speed: a 2-s, 100-kHz log of the physical process "
          f"(data/physical-default.json, constant E_W = 21.1 V, seed 1; "
          f"{sources[0].get('samples', '?')} samples, {sources[0].get('short_circuits', '?')} short "
          f"circuits, {sources[0].get('arcs', '?')} arcs; the fit usable: {usable}), "
          f"gmaw-ident {flags}, {len(bash_rows)} runs{load_text}.")
    print()
    print("| measure | timer | min | median | target | met (median) |")
    print("|---|---|---|---|---|---|")
    timers = [("bash time (1 ms)", bash_rows)]
    if gnu_rows:
        timers.append(("/usr/bin/time (10 ms, CPU truncated)", gnu_rows))
    for index, label in ((0, "wall time"), (1, "CPU time (user + system)")):
        for timer, rows in timers:
            values = [r[index] for r in rows]
            low, median = min(values), statistics.median(values)
            print(f"| {label} | {timer} | {low * 1e3:.0f} ms | {median * 1e3:.0f} ms | under "
                  f"{SPEED_TARGET_S * 1e3:.0f} ms | {'yes' if median < SPEED_TARGET_S else '**no**'} |")
    print()
    print("Each run, wall / CPU by bash time" + (" and by /usr/bin/time: " if gnu_rows else ": ") +
          "; ".join(f"{w * 1e3:.0f} / {c * 1e3:.0f} ms" +
                    (f" ({gnu_rows[k][0] * 1e3:.0f} / {gnu_rows[k][1] * 1e3:.0f} ms)"
                     if k < len(gnu_rows) else "")
                    for k, (w, c) in enumerate(bash_rows)) + ".")


if __name__ == "__main__":
    main()
